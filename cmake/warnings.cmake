# Warning flags and floating-point reproducibility, as INTERFACE targets linked privately.
add_library(selfright_warnings INTERFACE)
target_compile_options(selfright_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast
  -Wnon-virtual-dtor -Woverloaded-virtual -Wdouble-promotion -Wimplicit-fallthrough
  -Wnull-dereference -Wcast-align -Wunused -Wformat=2)
if(SELFRIGHT_WARNINGS_AS_ERRORS)
  target_compile_options(selfright_warnings INTERFACE -Werror)
endif()

# -ffp-contract=off: no fused multiply-add contraction, so a map computed at -O0 and -O2 is the
# same map (Box2D does the same). Never -ffast-math.
add_library(selfright_options INTERFACE)
target_compile_options(selfright_options INTERFACE -ffp-contract=off)
