itraj_add_test(sources DEPS interacttraj::sources LABELS data)
