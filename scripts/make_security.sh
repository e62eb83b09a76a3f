#!/usr/bin/env bash
# Makes TEST credentials for DDS Security (Fast DDS builtin PKI-DH, Access-Permissions, AES-GCM-GMAC):
# one CA (it is both the identity CA and the permissions CA), one identity certificate and key per
# participant, governance.xml and one permissions.xml per participant, both signed by the CA (S/MIME).
#
#   scripts/make_security.sh OUT_DIR [NAME[:ro] ...]      default names: robot1 robot2 fleet manager:ro
#
# NAME        may publish and subscribe every semmap/* topic (a robot, the fleet map).
# NAME:ro     may only subscribe to semmap/* (a fleet manager that reads the map).
#
# Output (what dds.security.dir / dds.security.identity expect, see docs/dds.md "Security"):
#   OUT_DIR/ca.pem, ca.key                     the CA certificate and its private key
#   OUT_DIR/governance.xml, governance.p7s     the domain rules, and the same signed
#   OUT_DIR/NAME/cert.pem, key.pem             NAME's identity certificate and private key
#   OUT_DIR/NAME/permissions.xml, .p7s         what NAME may do, and the same signed
#
# Idempotent: an existing CA and existing keys are kept (a certificate is re-issued only when it is
# missing or not signed by the CA); the XML documents are rewritten and re-signed every run.
# These are test credentials with unencrypted private keys: never commit them, never deploy them.
set -euo pipefail

if [ $# -lt 1 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
  sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'
  [ $# -ge 1 ] && exit 0
  exit 2
fi
command -v openssl >/dev/null || { echo "make_security: openssl not found (Debian package openssl)" >&2; exit 1; }

out=$1
shift
names=("$@")
[ ${#names[@]} -eq 0 ] && names=(robot1 robot2 fleet manager:ro)

for entry in "${names[@]}"; do
  if ! [[ "$entry" =~ ^[A-Za-z0-9_.-]+(:ro)?$ ]]; then
    echo "make_security: '$entry': expected NAME or NAME:ro with NAME of letters, digits, _ . -" >&2
    exit 2
  fi
done

mkdir -p "$out"
umask 077  # private keys readable by their owner only

# Fast DDS 2.9 matches a grant's subject_name against the certificate's subject printed in RFC 2253
# order (most specific first); "C=SE, O=..., CN=..." (openssl's order) is refused at participant
# creation without a message saying why.
subject_of() { echo "CN=$1, O=semmap test, C=SE"; }
openssl_subject() { echo "/C=SE/O=semmap test/CN=$1"; }
# Validity of the permission grants; certificates last 10 years from their creation.
not_before=2024-01-01T00:00:00
not_after=2036-01-01T00:00:00

ca_key=$out/ca.key
ca_cert=$out/ca.pem
if [ ! -s "$ca_key" ] || [ ! -s "$ca_cert" ]; then
  # digitalSignature: the CA signs the governance and permissions documents (S/MIME) too.
  openssl req -x509 -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -days 3650 \
    -keyout "$ca_key" -out "$ca_cert" -subj "$(openssl_subject "semmap test CA")" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" 2>/dev/null
  echo "make_security: new CA $ca_cert"
fi

sign() {  # sign XML P7S: S/MIME, clear text, by the CA (the permissions CA)
  openssl smime -sign -in "$1" -text -out "$2" -signer "$ca_cert" -inkey "$ca_key"
}

domains='<domains><id_range><min>0</min><max>232</max></id_range></domains>'

cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- semmap test governance (made by scripts/make_security.sh): only authenticated participants
     with valid permissions join; every semmap/* topic is access-controlled and encrypted. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>semmap/*</topic_expression>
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
EOF
sign "$out/governance.xml" "$out/governance.p7s"

for entry in "${names[@]}"; do
  name=${entry%%:*}
  mode=rw
  [ "$entry" != "$name" ] && mode=${entry#*:}
  dir=$out/$name
  mkdir -p "$dir"
  if [ ! -s "$dir/key.pem" ] || [ ! -s "$dir/cert.pem" ] ||
     ! openssl verify -CAfile "$ca_cert" "$dir/cert.pem" >/dev/null 2>&1; then
    [ -s "$dir/key.pem" ] || openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$dir/key.pem"
    openssl req -new -key "$dir/key.pem" -subj "$(openssl_subject "$name")" -out "$dir/cert.csr"
    openssl x509 -req -in "$dir/cert.csr" -CA "$ca_cert" -CAkey "$ca_key" -set_serial "0x$(openssl rand -hex 8)" \
      -days 3650 -sha256 -out "$dir/cert.pem" 2>/dev/null
    rm -f "$dir/cert.csr"
    echo "make_security: new identity $dir/cert.pem ($(subject_of "$name"))"
  fi
  publish=""
  [ "$mode" = rw ] && publish="<publish><topics><topic>semmap/*</topic></topics></publish>"
  cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- semmap test permissions of $name ($mode), made by scripts/make_security.sh -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$(subject_of "$name")</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains
        $publish
        <subscribe><topics><topic>semmap/*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
done
echo "make_security: credentials for ${names[*]} in $out"
