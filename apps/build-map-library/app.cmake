itraj_add_app(build-map-library DEPS interacttraj::mapgen)
