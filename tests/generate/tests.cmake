itraj_add_test(generate DEPS interacttraj::generate interacttraj::mapgen)
