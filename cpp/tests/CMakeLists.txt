find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(meshloom_tests
  test_backends.cpp
  test_stretching.cpp
  test_curve.cpp
  test_tfi.cpp
  test_domain_vertex.cpp
  test_hyperbolic.cpp
  test_hyperbolic_3d.cpp
  test_marching_tetrahedra.cpp
  test_region_growing.cpp
  test_boundary_points.cpp
  test_topology.cpp
  test_skeleton.cpp
  test_loop_removal.cpp
  test_fuzzy_connectedness.cpp
  test_quality.cpp
  test_airfoil.cpp
  test_successive_layers.cpp
  test_elliptic.cpp
  test_elliptic_3d.cpp
  test_elliptic_3d_wall.cpp
  test_elliptic_3d_slide.cpp
  test_elliptic_3d_hold.cpp
  test_elliptic_3d_tm.cpp
  test_elliptic_3d_mixed.cpp
  test_edge_curve.cpp
  test_elliptic_thin.cpp
  test_elliptic_translated.cpp
  test_cgns.cpp
)
target_link_libraries(meshloom_tests PRIVATE meshloom::meshloom GTest::gtest_main)
gtest_discover_tests(meshloom_tests DISCOVERY_TIMEOUT 60)
