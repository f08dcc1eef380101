itraj_add_test(model LABELS torch DEPS interacttraj::model itraj_test_synth)
