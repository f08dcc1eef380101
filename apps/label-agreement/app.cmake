itraj_add_app(label-agreement DEPS interacttraj::eval interacttraj::io)
