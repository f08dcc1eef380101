itraj_add_bench(bench_interpret DEPS interacttraj::pipeline interacttraj::viz)
target_link_libraries(bench_interpret PRIVATE nlohmann_json::nlohmann_json)
