# The standard library: predicate declarations (embedded into the interpreter) and models.
set(SPBD_STDLIB_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
