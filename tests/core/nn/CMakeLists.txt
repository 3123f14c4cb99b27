# Tests for core/nn.
samp_add_test(nn_layers_test
  SOURCES layers_test.cc
  LIBS samp::nn)
