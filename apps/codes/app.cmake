itraj_add_app(codes DEPS interacttraj::codes interacttraj::io)
