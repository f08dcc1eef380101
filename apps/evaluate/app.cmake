itraj_add_app(evaluate DEPS interacttraj::eval)
