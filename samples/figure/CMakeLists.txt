# The procedural figure: a low-poly human posed by skinning, and a writer of Blender 3.x's
# PLY layout. The shipped sample (tools/make_sample.cpp), keybake bench and the tests use it.
add_library(keybake_figure STATIC figure.cpp blender_ply.cpp)
kb_library(keybake_figure)
target_link_libraries(keybake_figure PUBLIC keybake_core)
