itraj_add_test(tensor LABELS torch DEPS interacttraj::tensor itraj_test_synth)
