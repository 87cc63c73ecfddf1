# Each area keeps its tests in its own folder and CMakeLists; every test file
# is test_<what>.cpp; shared fixtures are in tests/support/.
#   default suite: `ctest -LE validate`   long physics validations: `ctest -L validate`
# A validation carries the ctest label `validate` and a GoogleTest suite name
# starting with Validate, so `--gtest_filter=Validate*` finds it too.
include(GoogleTest)
foreach(area engine scene io analysis render app)
  add_subdirectory(${area})
endforeach()
