samp_add_test(seeded_random_test SOURCES seeded_random_test.cc LIBS samp::base)
