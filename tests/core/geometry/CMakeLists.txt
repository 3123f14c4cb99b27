samp_add_test(geometry_test SOURCES geometry_test.cc LIBS samp::geometry)
