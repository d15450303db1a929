# The build itself: a plain build of the program configures with GoogleTest and Google
# Benchmark made unfindable, and its meihua links neither.
add_test(NAME cli.plain_build_needs_no_test_libraries COMMAND sh -c
  "rm -rf '${CMAKE_BINARY_DIR}/test-scratch/plain-build' && \
   ${CMAKE_COMMAND} -S '${CMAKE_SOURCE_DIR}' -B '${CMAKE_BINARY_DIR}/test-scratch/plain-build' -G Ninja \
     -DMEIHUA_BUILD_TESTS=OFF -DMEIHUA_BUILD_BENCHMARKS=OFF \
     -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON >/dev/null && \
   ninja -C '${CMAKE_BINARY_DIR}/test-scratch/plain-build' -t commands meihua > '${CMAKE_BINARY_DIR}/test-scratch/plain-build/commands.txt' && \
   grep -q -- '-o meihua ' '${CMAKE_BINARY_DIR}/test-scratch/plain-build/commands.txt' && \
   ! grep -E 'gtest|benchmark' '${CMAKE_BINARY_DIR}/test-scratch/plain-build/commands.txt'")
set_tests_properties(cli.plain_build_needs_no_test_libraries PROPERTIES TIMEOUT 120)
