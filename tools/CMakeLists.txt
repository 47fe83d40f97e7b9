# Writes the shipped sample (samples/wave) from the procedural figure.
add_executable(keybake-make-sample make_sample.cpp)
target_compile_options(keybake-make-sample PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake-make-sample PRIVATE keybake_figure)

# Prints the weight tables of docs/schemes.md.
add_executable(keybake-weights-table weights_table.cpp)
target_compile_options(keybake-weights-table PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake-weights-table PRIVATE keybake_core)
