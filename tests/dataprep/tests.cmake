itraj_add_test(dataprep DEPS interacttraj::dataprep interacttraj::io interacttraj::sources LABELS data)
