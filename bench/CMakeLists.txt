# Benchmarks of the .task language front end: parse, format and tree memory on 10 MB of tasks.
find_package(benchmark REQUIRED)

add_executable(spbd_bench_syntax syntax_bench.cpp)
target_link_libraries(spbd_bench_syntax PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)
# BM_Lex times the lexer as parse() runs it, through the library's internal header.
target_include_directories(spbd_bench_syntax PRIVATE ${PROJECT_SOURCE_DIR}/interpreter)
