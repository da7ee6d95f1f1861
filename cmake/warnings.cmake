# Warning flags and floating-point reproducibility, as INTERFACE targets linked privately.
# -Wnull-dereference is left out: GCC 12 reports false positives inside inlined libstdc++ and
# nlohmann::json code at -O1 and above.
add_library(selfright_warnings INTERFACE)
target_compile_options(selfright_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast
  -Wnon-virtual-dtor -Woverloaded-virtual -Wdouble-promotion -Wimplicit-fallthrough
  -Wcast-align -Wunused -Wformat=2)
if(SELFRIGHT_WARNINGS_AS_ERRORS)
  target_compile_options(selfright_warnings INTERFACE -Werror)
endif()

# -ffp-contract=off: no fused multiply-add contraction, so a map computed at -O0 and -O2 is the
# same map (Box2D does the same). Never -ffast-math.
add_library(selfright_options INTERFACE)
target_compile_options(selfright_options INTERFACE -ffp-contract=off)
