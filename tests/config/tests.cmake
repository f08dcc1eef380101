itraj_add_test(config DEPS interacttraj::config)
