# Benchmarks of the .task language front end: parse, format and tree memory on 10 MB of tasks.
find_package(benchmark REQUIRED)

add_executable(spbd_bench_syntax syntax_bench.cpp)
target_link_libraries(spbd_bench_syntax PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)
