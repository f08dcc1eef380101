itraj_add_app(train DEPS interacttraj::train)
