#!/usr/bin/env bash
# Makes a throw-away certificate authority and a server certificate it
# signed, for trying TLS and for the tests (tests/reliability): never for
# production, where certificates come from your own authority.
#
#   scripts/make-test-certs.sh DIR
#
# DIR/ca.crt           the authority's certificate: clients' --tls_ca_file
# DIR/server.crt, .key the server's chain and key, for localhost and
#                      127.0.0.1: --tls_cert_file, --tls_key_file
# DIR/other_ca.crt     an unrelated authority (a client that trusts only it
#                      must refuse the server)
# Valid for 2 days; ECDSA P-256 keys (fast to make).
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 DIR" >&2; exit 2; }
out="$1"
mkdir -p "$out"
cd "$out"
key=(-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes)
openssl req -x509 "${key[@]}" -days 2 -subj "/CN=SAMP test CA" \
  -keyout ca.key -out ca.crt 2>/dev/null
openssl req "${key[@]}" -subj "/CN=localhost" -keyout server.key -out server.csr 2>/dev/null
printf 'subjectAltName=DNS:localhost,IP:127.0.0.1\nbasicConstraints=CA:FALSE\n' > server.ext
openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 2 \
  -extfile server.ext -out server.crt 2>/dev/null
openssl req -x509 "${key[@]}" -days 2 -subj "/CN=Some other CA" \
  -keyout other_ca.key -out other_ca.crt 2>/dev/null
rm -f server.csr server.ext ca.srl
chmod 600 ./*.key
