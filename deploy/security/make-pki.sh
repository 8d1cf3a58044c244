#!/usr/bin/env bash
# A demo PKI for DDS Security (Cyclone DDS 0.10 built-in plugins), made with
# openssl: an Identity CA, a separate Permissions CA, one identity (EC P-256
# key + certificate) per service instance, the governance and, per identity,
# its permissions, signed with `openssl smime` by the Permissions CA.
#
#   deploy/security/make-pki.sh [--out DIR] [--scenario FILE] [--identity NAME[=ROLE]]...
#
#   --out DIR                 the PKI folder (default deploy/security/pki, gitignored)
#   --scenario FILE           one agent identity per vehicle of FILE
#                             (default deploy/scenarios/demo.textproto)
#   --identity NAME[=ROLE]    one more identity (ROLE default agent); repeatable
#
# Roles and what they may publish (every other topic: denied):
#   traffic   wellclear/plot, wellclear/truth, wellclear/status
#   tracker   wellclear/track, wellclear/status
#   agent     wellclear/vehicle_state, wellclear/status
#   monitor   wellclear/conflict, wellclear/status
#   operator  wellclear/mission
#   recorder  wellclear/status (its own health only)
# and subscribe: each service the topics it reads plus status; operator and
# recorder every wellclear topic. Partitions: wellclear/track and
# wellclear/vehicle_state in the default partition and every airspace
# sector's ("sector/*", docs/sectors.md), every other topic in the default
# partition only.
#
# Idempotent: what exists is kept (the CAs, keys, certificates), a document
# is signed again only when its text changed. Prints what it made. Ends with
# deploy/security/check-pki.sh on the result.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=$here/pki
scenario=$here/../scenarios/demo.textproto
extra=()
need() { [[ $# -ge 2 && -n $2 ]] || { echo "make-pki.sh: $1 needs a value (see --help)" >&2; exit 2; }; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) need "$@"; out=$2; shift 2 ;;
    --scenario) need "$@"; scenario=$2; shift 2 ;;
    --identity) need "$@"; extra+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,29p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make-pki.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -f $scenario ]] || { echo "make-pki.sh: --scenario '$scenario': no such file" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make-pki.sh: openssl is not installed (deploy/install-deps.sh)" >&2; exit 1; }

# The topics a role publishes and subscribes to (short names, wellclear/ prefix added).
publishes() {
  case "$1" in
    traffic) echo plot truth status ;;
    tracker) echo track status ;;
    agent) echo vehicle_state status ;;
    monitor) echo conflict status ;;
    operator) echo mission ;;
    recorder) echo status ;;
  esac
}
subscribes() {
  case "$1" in
    traffic) echo vehicle_state status ;;
    tracker) echo plot track vehicle_state status ;;
    agent) echo track vehicle_state mission status ;;
    monitor) echo vehicle_state mission track truth status ;;
    operator | recorder) echo vehicle_state mission plot track conflict truth status ;;
  esac
}

# name:role of every identity: the services, the scenario's vehicles, --identity.
identities=(traffic:traffic tracker:tracker monitor:monitor recorder:recorder operator:operator)
while read -r id; do identities+=("$id:agent"); done < <(
  awk '/^vehicles *\{/ { in_vehicle = 1 }
       in_vehicle && /^  id: *"/ { split($0, q, "\""); print q[2] }
       /^\}/ { in_vehicle = 0 }' "$scenario")
for e in "${extra[@]}"; do
  name=${e%%=*} role=agent
  [[ $e == *=* ]] && role=${e#*=}
  [[ $name =~ ^[A-Za-z0-9_.-]+$ ]] ||
    { echo "make-pki.sh: --identity '$e': the name may hold letters, digits, '_', '.', '-'" >&2; exit 2; }
  [[ -n $(publishes "$role") ]] ||
    { echo "make-pki.sh: --identity '$e': unknown role '$role' (traffic, tracker, agent, monitor, operator, recorder)" >&2; exit 2; }
  identities+=("$name:$role")
done

mkdir -p "$out/identities"
out=$(cd "$out" && pwd)
made() { echo "make-pki: made ${1#"$out"/}"; }
days=3650

# ca NAME SUBJECT: a self-signed CA certificate NAME.pem with its key NAME.key.
ca() {
  if [[ -f $out/$1.pem ]]; then
    [[ -f $out/$1.key ]] && return
    echo "make-pki.sh: $out/$1.pem without its key $1.key: cannot sign with it" >&2
    exit 1
  fi
  (umask 077 && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/$1.key" 2>/dev/null)
  openssl req -x509 -new -key "$out/$1.key" -subj "$2" -days "$days" -sha256 \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out "$out/$1.pem"
  made "$out/$1.pem"
}
ca identity_ca "/O=wellclear/CN=wellclear Identity CA"
ca permissions_ca "/O=wellclear/CN=wellclear Permissions CA"

# sign XML: XML's text signed into XML minus .xml plus .p7s, when the text changed.
sign() {
  local xml=$1 text=$2 p7s=${1%.xml}.p7s
  if [[ -f $xml && -f $p7s && $(cat "$xml") == "$text" ]]; then return; fi
  printf '%s\n' "$text" >"$xml"
  openssl smime -sign -in "$xml" -text -out "$p7s" -signer "$out/permissions_ca.pem" \
    -inkey "$out/permissions_ca.key"
  made "$p7s"
}

# Permissions are valid as long as the Permissions CA (deterministic, so a
# second run changes nothing).
iso() { date -u -d "$(openssl x509 -in "$out/permissions_ca.pem" -noout "-$1" | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S; }
not_before=$(iso startdate) not_after=$(iso enddate)
domains='<domains><id_range><min>0</min><max>230</max></id_range></domains>'

sign "$out/governance.xml" "<?xml version=\"1.0\" encoding=\"UTF-8\"?>
<!-- wellclear DDS Security governance (deploy/security/make-pki.sh): only
     authenticated participants with permissions join, discovery encrypted,
     liveliness and every RTPS message signed, every topic's data encrypted,
     reading and writing every topic need a grant. -->
<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"
     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>"

topics() { for t in "$@"; do printf '<topic>wellclear/%s</topic>' "$t"; done; }
# The topics that airspace sectors split over the partitions sector/<i>/<j>
# (docs/sectors.md): granted in the default partition and every sector's.
# Every other topic is granted in the default partition only (a criteria
# without <partitions> is the default partition, DDS Security 9.4.1.3.2.3.1.4).
sectored=" track vehicle_state "
# criteria publish|subscribe TOPIC...: the grant of those topics, one
# element for the default partition's and one for the sectored ones.
criteria() {
  local kind=$1 t plain=() split=()
  shift
  for t in "$@"; do
    if [[ $sectored == *" $t "* ]]; then split+=("$t"); else plain+=("$t"); fi
  done
  if [[ ${#plain[@]} -gt 0 ]]; then
    printf '<%s><topics>%s</topics></%s>' "$kind" "$(topics "${plain[@]}")" "$kind"
  fi
  if [[ ${#split[@]} -gt 0 ]]; then
    printf '<%s><topics>%s</topics><partitions><partition></partition><partition>sector/*</partition></partitions></%s>' \
      "$kind" "$(topics "${split[@]}")" "$kind"
  fi
}
for entry in "${identities[@]}"; do
  name=${entry%%:*} role=${entry#*:}
  dir=$out/identities/$name
  mkdir -p "$dir"
  subject="/O=wellclear/CN=$name"
  if [[ ! -f $dir/key.pem || ! -f $dir/cert.pem ]]; then
    (umask 077 && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem" 2>/dev/null)
    openssl req -new -key "$dir/key.pem" -subj "$subject" |
      openssl x509 -req -CA "$out/identity_ca.pem" -CAkey "$out/identity_ca.key" \
        -set_serial "0x$(openssl rand -hex 8)" -days "$days" -sha256 -out "$dir/cert.pem" 2>/dev/null
    made "$dir/cert.pem"
  fi
  # shellcheck disable=SC2046 # the topic lists are words
  sign "$dir/permissions.xml" "<?xml version=\"1.0\" encoding=\"UTF-8\"?>
<!-- $name ($role): deploy/security/make-pki.sh -->
<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"
     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">
  <permissions>
    <grant name=\"$name\">
      <subject_name>CN=$name,O=wellclear</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains
        $(criteria publish $(publishes "$role"))
        $(criteria subscribe $(subscribes "$role"))
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>"
done

names=()
for entry in "${identities[@]}"; do names+=("${entry%%:*}"); done
bash "$here/check-pki.sh" --pki "$out" "${names[@]}"
