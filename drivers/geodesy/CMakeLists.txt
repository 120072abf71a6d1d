# netrec_geodesy: WGS-84 geodetic <-> ECEF <-> local NED, covariance rotation, lever arm.
add_library(netrec_geodesy src/wgs84.cpp)
target_include_directories(netrec_geodesy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_geodesy PUBLIC Eigen3::Eigen PRIVATE netrec_options)
