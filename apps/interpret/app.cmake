itraj_add_app(interpret DEPS interacttraj::text interacttraj::llm interacttraj::codes)
