# Tests for core/nn.
samp_add_test(nn_layers_test
  SOURCES layers_test.cc
  LIBS samp::nn)

samp_add_test(nn_safetensors_test
  SOURCES safetensors_test.cc
  LIBS samp::nn absl::strings)
