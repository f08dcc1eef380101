itraj_add_test(metrics DEPS interacttraj::metrics)
