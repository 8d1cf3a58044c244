#!/usr/bin/env bash
# deploy/security/make-pki.sh and check-pki.sh (issue 10): the PKI has two
# different CAs, one identity per service and per scenario vehicle, grants
# as the issue says, documents that verify against the Permissions CA only;
# a second run changes nothing; check-pki.sh fails, naming the problem, when
# the Identity CA and the Permissions CA are one certificate or one key, or
# when an identity signed its own permissions; make-pki.sh
# does not replace a CA whose key is not there.
#
#   tests/security/pki_test.sh [--source-dir DIR]
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
[[ ${1:-} == --source-dir ]] && src=$2
make_pki=$src/deploy/security/make-pki.sh check_pki=$src/deploy/security/check-pki.sh
work=$(mktemp -d /tmp/wellclear_pki_test.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }
# expect CODE TEXT CMD...: CMD exits CODE and prints TEXT (stdout or stderr).
expect() {
  local code=$1 text=$2; shift 2
  local out rc=0
  out=$("$@" 2>&1) || rc=$?
  if [[ $rc -ne $code ]]; then fail "$* exited $rc, expected $code: $out"
  elif [[ $out != *"$text"* ]]; then fail "$* did not print '$text': $out"
  else pass "$* -> $code, '$text'"; fi
}

# Usage.
expect 0 "--out DIR" bash "$make_pki" --help
expect 2 "unknown option '--bogus'" bash "$make_pki" --bogus
expect 2 "unknown role 'pilot'" bash "$make_pki" --out "$work/x" --identity eve=pilot
expect 0 "--pki DIR" bash "$check_pki" --help
expect 1 "identity_ca.pem is missing" bash "$check_pki" --pki "$work/none"

# A PKI for the demo scenario, plus one identity added by hand.
pki=$work/pki
first=$(bash "$make_pki" --out "$pki" --identity uav7=agent)
echo "$first"
ids=(traffic tracker monitor recorder operator uav1 uav2 uav3 uav4 uav5 uav6 uav7)
for id in "${ids[@]}"; do
  [[ $first == *"made identities/$id/cert.pem"* ]] || fail "no identity made for $id"
done
made=$(grep -c '^make-pki: made' <<<"$first" || true)
[[ $made -eq $((3 + 2 * ${#ids[@]})) ]] || fail "made $made files, expected $((3 + 2 * ${#ids[@]}))"
[[ $first == *"check-pki: $pki: ok"* ]] || fail "make-pki.sh did not end with a passing check"

# Idempotent: a second run makes nothing and leaves every file as it was.
sums=$(cd "$pki" && find . -type f | sort | xargs sha256sum)
second=$(bash "$make_pki" --out "$pki" --identity uav7=agent)
if grep -q '^make-pki: made' <<<"$second"; then fail "second run made files: $second"; else pass "second run made nothing"; fi
[[ $(cd "$pki" && find . -type f | sort | xargs sha256sum) == "$sums" ]] || fail "second run changed files"

# Two different CAs; keys private.
[[ $(openssl x509 -in "$pki/identity_ca.pem" -noout -fingerprint -sha256) != \
   $(openssl x509 -in "$pki/permissions_ca.pem" -noout -fingerprint -sha256) ]] || fail "one CA"
[[ $(stat -c %a "$pki/identities/tracker/key.pem") == 600 ]] || fail "tracker key is not mode 600"

# Documents verify against the Permissions CA and not against the Identity CA.
verify() { openssl smime -verify -in "$1" -CAfile "$2" -out /dev/null 2>/dev/null; }
for doc in governance.p7s identities/tracker/permissions.p7s; do
  verify "$pki/$doc" "$pki/permissions_ca.pem" || fail "$doc does not verify against the Permissions CA"
  verify "$pki/$doc" "$pki/identity_ca.pem" && fail "$doc verifies against the Identity CA"
done
openssl verify -CAfile "$pki/identity_ca.pem" "$pki/identities/uav1/cert.pem" >/dev/null ||
  fail "uav1's certificate is not issued by the Identity CA"
grep -q '<allow_unauthenticated_participants>false<' "$pki/governance.xml" || fail "governance admits unauthenticated participants"
grep -q '<enable_join_access_control>true<' "$pki/governance.xml" || fail "governance: no join access control"
grep -q '<data_protection_kind>ENCRYPT<' "$pki/governance.xml" || fail "governance: data not encrypted"

# Grants: who publishes what (the topics of each identity's <publish> elements).
publishes() {
  grep -o '<publish>.*</publish>' "$pki/identities/$1/permissions.xml" |
    grep -o '<topic>[^<]*</topic>' | tr -d '\n'
}
only_tracker=1
for id in "${ids[@]}"; do
  p=$(publishes "$id")
  if [[ $id == tracker ]]; then [[ $p == *wellclear/track\<* ]] || fail "tracker may not publish track"
  elif [[ $p == *wellclear/track\<* ]]; then fail "$id may publish track"; only_tracker=0; fi
done
[[ $only_tracker -eq 1 ]] && pass "only the tracker publishes wellclear/track"
[[ $(publishes traffic) == *wellclear/plot*wellclear/truth* ]] || fail "traffic may not publish plot and truth"
[[ $(publishes uav7) == *wellclear/vehicle_state* ]] || fail "uav7 may not publish vehicle_state"
[[ $(publishes monitor) == *wellclear/conflict* ]] || fail "monitor may not publish conflict"
[[ $(publishes operator) == "<topic>wellclear/mission</topic>" ]] || fail "operator: $(publishes operator)"
[[ $(publishes recorder) == "<topic>wellclear/status</topic>" ]] || fail "recorder: $(publishes recorder)"
# Partitions: track and vehicle_state in "" and every sector's, the others
# in the default partition only (no <partitions>).
tracker_xml=$(cat "$pki/identities/tracker/permissions.xml")
[[ $tracker_xml == *'<publish><topics><topic>wellclear/status</topic></topics></publish>'* ]] ||
  fail "tracker: status not granted in the default partition only"
[[ $tracker_xml == *'<topic>wellclear/track</topic></topics><partitions><partition></partition><partition>sector/*</partition></partitions></publish>'* ]] ||
  fail "tracker: track not granted in every sector"
[[ $(cat "$pki/identities/uav7/permissions.xml") == *'<topic>wellclear/vehicle_state</topic></topics><partitions><partition></partition><partition>sector/*</partition></partitions></publish>'* ]] ||
  fail "uav7: vehicle_state not granted in every sector"
pass "sectored topics granted in every sector's partition, the others in the default one"
grep -q '<subject_name>CN=uav1,O=wellclear</subject_name>' "$pki/identities/uav1/permissions.xml" ||
  fail "uav1's grant is not for its certificate's subject"
[[ $(openssl x509 -in "$pki/identities/uav1/cert.pem" -noout -subject) == "subject=O = wellclear, CN = uav1" ]] ||
  fail "uav1's subject: $(openssl x509 -in "$pki/identities/uav1/cert.pem" -noout -subject)"

# A PKI handed out without the Permissions CA's key: make-pki.sh does not
# replace that CA, it says why it cannot sign.
nokey=$work/nokey
cp -r "$pki" "$nokey"
rm "$nokey/permissions_ca.key"
expect 1 "permissions_ca.pem without its key permissions_ca.key" bash "$make_pki" --out "$nokey" --identity uav7=agent
cmp -s "$pki/permissions_ca.pem" "$nokey/permissions_ca.pem" || fail "make-pki.sh replaced a CA without its key"

expect 0 "ok (separate Identity and Permissions CAs; tracker uav1)" bash "$check_pki" --pki "$pki" tracker uav1
expect 1 "identity 'nobody'" bash "$check_pki" --pki "$pki" nobody

# One CA for both: the same certificate, or a second certificate of the same key.
same=$work/same
cp -r "$pki" "$same"
cp "$same/identity_ca.pem" "$same/permissions_ca.pem"
expect 1 "the Identity CA and the Permissions CA are the same certificate" bash "$check_pki" --pki "$same"
openssl req -x509 -new -key "$same/identity_ca.key" -subj "/O=wellclear/CN=another name" -days 30 \
  -out "$same/permissions_ca.pem"
expect 1 "the Identity CA and the Permissions CA have the same key" bash "$check_pki" --pki "$same"

# Permissions a participant signed itself with its identity key.
self=$work/self
cp -r "$pki" "$self"
openssl smime -sign -in "$self/identities/uav1/permissions.xml" -text \
  -out "$self/identities/uav1/permissions.p7s" -signer "$self/identities/uav1/cert.pem" \
  -inkey "$self/identities/uav1/key.pem"
expect 1 "identity 'uav1': permissions.p7s is not signed by the Permissions CA" bash "$check_pki" --pki "$self" uav1

if [[ $failures -gt 0 ]]; then echo "pki_test: $failures failure(s)" >&2; exit 1; fi
echo "pki_test: all checks passed"
