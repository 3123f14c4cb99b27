# Fails unless each kernel object (core/model/kernel_impl.cc compiled for one
# variant: an x86-64 level, or v4 with AVX512_BF16) defines exactly one
# global symbol, its own variant's Describe().
# Any other global or weak definition - an inline function or template the
# compiler emitted out of line - could be picked by the linker for the whole
# program, AVX-512 code included (core/model/kernel_variants.h).
#   cmake -DNM=nm -DOBJECTS="a.o;b.o" -P check_kernel_symbols.cmake
foreach(object IN LISTS OBJECTS)
  # The object library is samp_model_kernel_<variant> (core/model/CMakeLists.txt),
  # and its namespace is the variant's.
  if(NOT object MATCHES "samp_model_kernel_(v[234]|bf16)\\.dir")
    message(FATAL_ERROR "${object} is not a kernel variant's object")
  endif()
  set(variant "${CMAKE_MATCH_1}")
  execute_process(COMMAND "${NM}" --defined-only --extern-only -C "${object}"
    OUTPUT_VARIABLE symbols RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "${NM} failed on ${object}")
  endif()
  string(REGEX REPLACE "\n$" "" symbols "${symbols}")
  string(REPLACE "\n" ";" lines "${symbols}")
  set(describes 0)
  foreach(line IN LISTS lines)
    if(line MATCHES " T samp::model::kernel::${variant}::Describe\\(\\)$")
      math(EXPR describes "${describes} + 1")
    else()
      message(FATAL_ERROR "${object} exports more than its own Describe(): '${line}'")
    endif()
  endforeach()
  if(NOT describes EQUAL 1)
    message(FATAL_ERROR "${object} does not define its variant's Describe()")
  endif()
  message(STATUS "${object}: only Describe()")
endforeach()
