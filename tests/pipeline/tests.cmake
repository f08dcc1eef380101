itraj_add_test(pipeline DEPS interacttraj::pipeline)
