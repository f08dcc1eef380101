itraj_add_module(pipeline DEPS interacttraj::text interacttraj::mapgen interacttraj::generate
                               interacttraj::codes interacttraj::llm)
