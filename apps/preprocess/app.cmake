itraj_add_app(preprocess DEPS interacttraj::dataprep)
