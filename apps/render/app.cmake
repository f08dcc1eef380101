itraj_add_app(render DEPS interacttraj::viz interacttraj::io interacttraj::pipeline)
