itraj_add_test(model LABELS torch DEPS interacttraj::model interacttraj::train itraj_test_synth)
