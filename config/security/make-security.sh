#!/usr/bin/env bash
# Creates the DDS Security material of a stiction cell in OUT_DIR (default
# out/security, git-ignored; keys are generated, never committed):
#
#   ca.pem, ca.key            test CA (ECDSA P-256): identity CA and permissions CA
#   <role>/cert.pem, key.pem  one identity per role: joint, controller, recorder, operator
#   governance.xml/.p7s       every stiction/* topic encrypted and authenticated,
#                             unauthenticated participants refused
#   <role>/permissions.xml/.p7s
#                             joint: publish joint_state (and the ROS 2 mirror
#                             rt/joint_states), subscribe torque_command;
#                             controller: the reverse (+ publish diagnostics);
#                             recorder: subscribe only; operator: subscribe
#                             joint_state and diagnostics only
#   secure.xml                config/qos/secure.xml with its relative paths
#                             (file://out/security/...) made absolute for OUT_DIR,
#                             so nodes can be started from any directory
#
# Governance and permissions are signed by the CA with `openssl smime` (S/MIME,
# clear-signed text), as Fast DDS's builtin Access-Permissions plugin expects.
#
# Usage: bash config/security/make-security.sh [OUT_DIR] [--ca-name NAME]
#   --ca-name NAME  common name of the CA (a second, foreign CA in the tests)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out="out/security"
ca_name="stiction test CA"
while [ $# -gt 0 ]; do
  case "$1" in
    --ca-name) [ $# -ge 2 ] || { echo "make-security: --ca-name needs a value" >&2; exit 2; }
               ca_name="$2"; shift 2 ;;
    -h|--help) sed -n '2,24p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "make-security: unknown option '$1'" >&2; exit 2 ;;
    *) out="$1"; shift ;;
  esac
done
command -v openssl >/dev/null || { echo "make-security: openssl not found (bash scripts/install-deps.sh)" >&2; exit 1; }

mkdir -p "$out"
out="$(cd "$out" && pwd)"
umask 077  # private keys readable by the owner only

roles=(joint controller recorder operator)
subject_base="/C=DE/O=stiction"
days=3650

# --- CA -------------------------------------------------------------------
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$out/ca.key" 2>/dev/null
openssl req -x509 -new -key "$out/ca.key" -sha256 -days "$days" \
  -subj "$subject_base/CN=$ca_name" -out "$out/ca.pem"

# --- identities -----------------------------------------------------------
for role in "${roles[@]}"; do
  mkdir -p "$out/$role"
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
    -out "$out/$role/key.pem" 2>/dev/null
  openssl req -new -key "$out/$role/key.pem" -subj "$subject_base/CN=$role" \
    -out "$out/$role/cert.csr"
  openssl x509 -req -in "$out/$role/cert.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" \
    -CAcreateserial -CAserial "$out/ca.srl" -days "$days" -sha256 \
    -out "$out/$role/cert.pem" 2>/dev/null
  rm -f "$out/$role/cert.csr"
done

sign() {  # sign FILE.xml -> FILE.p7s with the CA
  openssl smime -sign -text -in "$1" -out "${1%.xml}.p7s" \
    -signer "$out/ca.pem" -inkey "$out/ca.key"
}

# --- governance -----------------------------------------------------------
# Patterns name every topic of every lane (stiction/<lane>/<topic><suffix>);
# they hold whether '*' may cross '/' or not.
cat > "$out/governance.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <!-- Only participants authenticated by the CA join the domain. -->
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>stiction/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <!-- AES-GCM: encrypted and authenticated, submessage and payload. -->
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <!-- The joint's ROS 2 mirror (sensor_msgs/msg/JointState): the
               state is no less private on the ROS topic. -->
          <topic_expression>rt/joint_states*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>stiction/*/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign "$out/governance.xml"

# --- permissions ----------------------------------------------------------
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
topics() {  # <publish|subscribe> topic...
  local kind="$1"; shift
  echo "        <$kind><topics>"
  for t in "$@"; do
    echo "          <topic>stiction/*/$t*</topic>"
  done
  echo "        </topics></$kind>"
}
mirror() {  # <publish|subscribe>: the joint's ROS 2 mirror, rt/joint_states[suffix]
  echo "        <$1><topics><topic>rt/joint_states*</topic></topics></$1>"
}
for role in "${roles[@]}"; do
  # The subject exactly as Fast DDS prints a certificate's (RFC 2253).
  subject="$(openssl x509 -in "$out/$role/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  case "$role" in
    joint)      rules="$(topics publish joint_state; mirror publish; topics subscribe torque_command)" ;;
    controller) rules="$(topics publish torque_command diagnostics; topics subscribe joint_state)" ;;
    recorder)   rules="$(topics subscribe joint_state torque_command diagnostics; mirror subscribe)" ;;
    operator)   rules="$(topics subscribe joint_state diagnostics; mirror subscribe)" ;;
  esac
  cat > "$out/$role/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="stiction_$role">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$rules
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$out/$role/permissions.xml"
done

# --- QoS profiles with absolute paths ------------------------------------
sed "s#file://out/security/#file://$out/#g" "$repo/config/qos/secure.xml" > "$out/secure.xml"
chmod 644 "$out/secure.xml" "$out"/*.pem "$out"/*.p7s "$out"/*/cert.pem "$out"/*/permissions.p7s

echo "make-security: CA '$ca_name' and identities for ${roles[*]} in $out"
echo "make-security: run nodes with --qos $out/secure.xml --profile secure_<role>"
