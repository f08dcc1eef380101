itraj_add_bench(bench_codes_metrics DEPS interacttraj::codes interacttraj::metrics interacttraj::io interacttraj::generate)
