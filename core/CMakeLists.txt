# hopperflow::core — plain data shared by every layer: Vec2, SceneDesc, Frame,
# FieldGrid, Error. No dependencies beyond the standard library.
add_library(hopperflow_core INTERFACE)
add_library(hopperflow::core ALIAS hopperflow_core)
target_include_directories(hopperflow_core INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(hopperflow_core INTERFACE cxx_std_20)
