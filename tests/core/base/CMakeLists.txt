samp_add_test(seeded_random_test SOURCES seeded_random_test.cc LIBS samp::base)
samp_add_test(quote_test SOURCES quote_test.cc LIBS samp::base)
