#!/usr/bin/env bash
# Checks libsamp_client.so's dynamic symbol table: the SONAME carries the ABI
# major version, the public API is exported, and nothing else is except the
# embedded samp.v1 wire code (kept interposable; see client/CMakeLists.txt).
#
# Usage: check_exports.sh LIBRARY
set -euo pipefail
lib=$1
fail() { echo "FAIL: $*" >&2; exit 1; }

soname=$(objdump -p "$lib" | awk '$1 == "SONAME" { print $2 }')
[[ "$soname" == "libsamp_client.so.0" ]] || fail "SONAME is '$soname', want libsamp_client.so.0"

symbols=$(nm -D --defined-only -C "$lib" | cut -d' ' -f3-)
for wanted in 'samp::client::Version()' 'samp::client::ErrorCodeName(' \
              'samp::client::Client::Connect(' 'samp::client::Client::SetScene(' \
              'samp::client::Client::PlanPath(' 'samp::client::Client::~Client()' \
              'samp::client::Client::CreateSession(' 'samp::client::Client::CloseSession(' \
              'samp::client::Client::SampleGoals(' 'samp::client::Client::StepFrames(' \
              'samp::client::Client::OpenFrameStream(' 'samp::client::FrameStream::Next()' \
              'samp::client::FrameStream::Finish()' 'samp::client::FrameStream::Cancel()' \
              'samp::client::PhaseName(' 'samp::client::EndReasonName(' \
              'samp::client::ActionName('; do
  grep -qF "$wanted" <<<"$symbols" || fail "missing export: $wanted"
done
leaked=$(grep -v -E 'samp::client::|samp::v1::|samp_2fv1_2fsamp_2eproto' <<<"$symbols" || true)
if [[ -n "$leaked" ]]; then
  echo "$leaked" | head -20 >&2
  fail "$(wc -l <<<"$leaked") symbols exported beyond the public API"
fi
internal=$(grep -E 'samp::client::internal::' <<<"$symbols" || true)
[[ -z "$internal" ]] || fail "internal symbols exported: $internal"
echo "PASS: $(wc -l <<<"$symbols") exported symbols, all public API or samp.v1 wire code"
