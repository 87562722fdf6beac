# shared/: the contracts host, firmware and HIL all compile. Header-only reference kernels that
# depend on the C++ standard library alone. Sources include them by layer path, e.g.
# "shared/body/body_network.h", so every #include says which layer it reaches into.
add_library(ep_shared INTERFACE)
add_library(ep::shared ALIAS ep_shared)
target_include_directories(ep_shared INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(ep_shared INTERFACE cxx_std_20)
