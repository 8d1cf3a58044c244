#!/usr/bin/env bash
# Checks a wellclear DDS Security PKI (deploy/security/make-pki.sh) before a
# secure start: the Identity CA and the Permissions CA exist and are two
# different certificates with two different keys, and the governance and
# the permissions of the given identities are signed by the Permissions CA.
#
#   deploy/security/check-pki.sh [--pki DIR] [IDENTITY...]
#
#   --pki DIR   the PKI folder (default deploy/security/pki)
#   IDENTITY    also check this identity: its certificate is issued by the
#               Identity CA, its permissions are signed by the Permissions CA
#
# Why the two CAs must differ: Cyclone DDS 0.10 verifies a permissions
# document by its S/MIME signature against the Permissions CA. When that CA
# also issued the identities, any participant can sign permissions of its
# own choosing with its identity key and they verify.
#
# Exit 0 when everything holds, 1 with one line per problem otherwise, 2 for
# a usage error.
set -euo pipefail
pki=$(cd "$(dirname "$0")" && pwd)/pki
identities=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --pki) [[ $# -ge 2 && -n $2 ]] || { echo "check-pki.sh: --pki needs a value (see --help)" >&2; exit 2; }
      pki=$2; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "check-pki.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) identities+=("$1"); shift ;;
  esac
done

problems=0
problem() { echo "check-pki: $pki: $*" >&2; problems=$((problems + 1)); }
fingerprint() { openssl x509 -in "$1" -noout -fingerprint -sha256 2>/dev/null; }
public_key() { openssl x509 -in "$1" -noout -pubkey 2>/dev/null; }
# verify SIGNED CA: the S/MIME document is signed by a certificate of CA.
verify() { openssl smime -verify -in "$1" -CAfile "$2" -out /dev/null 2>/dev/null; }

ica=$pki/identity_ca.pem pca=$pki/permissions_ca.pem
for f in "$ica" "$pca" "$pki/governance.p7s"; do
  [[ -f $f ]] || problem "$(basename "$f") is missing (run deploy/security/make-pki.sh)"
done
if [[ $problems -eq 0 ]]; then
  if [[ $(fingerprint "$ica") == "$(fingerprint "$pca")" ]]; then
    problem "the Identity CA and the Permissions CA are the same certificate:" \
      "any identity could sign its own permissions; make a separate Permissions CA"
  elif [[ $(public_key "$ica") == "$(public_key "$pca")" ]]; then
    problem "the Identity CA and the Permissions CA have the same key:" \
      "any identity could sign its own permissions; make a separate Permissions CA"
  fi
  verify "$pki/governance.p7s" "$pca" || problem "governance.p7s is not signed by the Permissions CA"
fi
for id in "${identities[@]}"; do
  dir=$pki/identities/$id
  if [[ ! -f $dir/cert.pem || ! -f $dir/key.pem || ! -f $dir/permissions.p7s ]]; then
    problem "identity '$id': cert.pem, key.pem or permissions.p7s missing in $dir"
    continue
  fi
  openssl verify -CAfile "$ica" "$dir/cert.pem" >/dev/null 2>&1 ||
    problem "identity '$id': cert.pem is not issued by the Identity CA"
  verify "$dir/permissions.p7s" "$pca" ||
    problem "identity '$id': permissions.p7s is not signed by the Permissions CA"
done
[[ $problems -eq 0 ]] || exit 1
echo "check-pki: $pki: ok (separate Identity and Permissions CAs${identities:+; ${identities[*]}})"
