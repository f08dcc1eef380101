itraj_add_test(codes DEPS interacttraj::codes)
