#!/usr/bin/env bash
# make-test-pki.sh OUT_DIR [DOMAIN_MAX]
#
# Makes what DDS Security (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC encryption)
# needs to protect the firmware's telemetry, for a TEST deployment: a certificate authority, an
# identity for the firmware (may publish rt/ep/*) and one for a monitor such as ep telemetry or
# the HIL harness (may subscribe to rt/ep/*), the governance document (unauthenticated
# participants are refused; discovery, liveliness and data encrypted) and the permissions
# document, both S/MIME-signed by the CA, and a Fast DDS profiles file with the participant
# profiles "ep_firmware" and "ep_telemetry" pointing at them:
#
#   ep-firmware ... --dds-profile OUT_DIR/profiles.xml
#   ep telemetry --dds-profile OUT_DIR/profiles.xml
#
# A robot in the field needs its keys made and kept on a trusted machine; this script keeps
# the CA key beside the rest, which is only right for tests and a lab. Existing files in OUT_DIR
# are never overwritten (the script refuses a folder that already has a CA).
set -euo pipefail

out=${1:?usage: make-test-pki.sh OUT_DIR [DOMAIN_MAX]}
domain_max=${2:-232}
command -v openssl >/dev/null || { echo "make-test-pki.sh: openssl is missing (apt-get install openssl)" >&2; exit 2; }
if [ -e "$out/ca.pem" ]; then
  echo "make-test-pki.sh: $out already has a CA (ca.pem); refusing to overwrite it" >&2
  exit 2
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
# Everything is made in a temporary folder and moved in at the end: no half-made set.
work=$(mktemp -d "$out/.pki.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
umask 077

days=3650
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

# The CA: an ECDSA P-256 key and a self-signed certificate.
openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
openssl req -new -x509 -key ca.key -out ca.pem -days "$days" -sha256 \
  -subj "/C=JP/O=Embodied Perceptron test/CN=ep test CA" 2>/dev/null

# An identity: key, certificate signed by the CA. Prints its subject in RFC 2253 form, which is
# how the permissions document names it.
make_identity() {  # name
  local name=$1
  openssl ecparam -name prime256v1 -genkey -noout -out "$name.key" 2>/dev/null
  openssl req -new -key "$name.key" -out "$name.csr" -sha256 \
    -subj "/C=JP/O=Embodied Perceptron test/CN=$name" 2>/dev/null
  openssl x509 -req -in "$name.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -out "$name.pem" \
    -days "$days" -sha256 2>/dev/null
  rm -f "$name.csr"
  openssl x509 -in "$name.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'
}
firmware_subject=$(make_identity ep_firmware)
monitor_subject=$(make_identity ep_telemetry)

cat > governance.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>$domain_max</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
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

grant() {  # name subject publish|subscribe
  cat <<XML
    <grant name="$1">
      <subject_name>$2</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>$domain_max</max></id_range></domains>
        <$3><topics><topic>rt/ep/*</topic></topics></$3>
      </allow_rule>
      <default>DENY</default>
    </grant>
XML
}
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
  echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
  echo '  <permissions>'
  grant ep_firmware "$firmware_subject" publish
  grant ep_telemetry "$monitor_subject" subscribe
  echo '  </permissions>'
  echo '</dds>'
} > permissions.xml

# Both documents signed by the CA (it is the permissions CA too).
for document in governance permissions; do
  openssl smime -sign -in "$document.xml" -text -out "$document.smime" -signer ca.pem \
    -inkey ca.key 2>/dev/null
done

participant() {  # profile identity
  cat <<XML
  <participant profile_name="$1">
    <rtps>
      <propertiesPolicy>
        <properties>
          <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
          <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://$out/ca.pem</value></property>
          <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://$out/$2.pem</value></property>
          <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://$out/$2.key</value></property>
          <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
          <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://$out/ca.pem</value></property>
          <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://$out/governance.smime</value></property>
          <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://$out/permissions.smime</value></property>
          <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
        </properties>
      </propertiesPolicy>
    </rtps>
  </participant>
XML
}
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">'
  participant ep_firmware ep_firmware
  participant ep_telemetry ep_telemetry
  echo '</profiles>'
} > profiles.xml

rm -f ca.srl
chmod 644 ./*.pem ./*.xml ./*.smime
mv ./* "$out"/
echo "make-test-pki.sh: test CA, identities ep_firmware and ep_telemetry, signed governance and"
echo "  permissions (domains 0..$domain_max) in $out; use --dds-profile $out/profiles.xml"
