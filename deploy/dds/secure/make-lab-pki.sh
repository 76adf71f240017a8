#!/bin/sh
# make-lab-pki.sh DIR: a lab PKI for running PBI with DDS-Security (deploy/dds/secure/README.md).
#
# Creates in DIR (made if missing; existing files are replaced):
#   ca.pem ca.key                     the lab CA (identity and permissions CA, EC P-256, 10 years)
#   <id>.pem <id>.key                 one certificate + key per identity (below), signed by the CA
#   governance.xml governance.p7s     domain rules: no unauthenticated participants, join access
#                                     control, discovery, liveliness, RTPS messages and data
#                                     encrypted (AES-GCM), read and write access control on every topic
#   permissions-<id>.xml / .p7s       per identity: exactly the topics it writes and reads, any
#                                     partition (PBI_PARTITION), domains 0-230
#   fastdds/<id>.xml                  a Fast DDS profile for FASTRTPS_DEFAULT_PROFILES_FILE (UDPv4,
#                                     discovery by unicast to PBI_SECURE_PEERS, below)
#   cyclone/<id>.xml                  a Cyclone DDS config for CYCLONEDDS_URI=file://...
#   env/<id>.env                      both variables, for `pbi up` launch lines or a shell
# PBI_SECURE_PEERS: the addresses of the machines that run secure Fast DDS services, space
#   separated (default 127.0.0.1, one machine). Fast DDS 2.9.1 (Debian 12) leaves a pair of
#   secure participants unauthenticated for good when the handshakes of several arrive on
#   its multicast and its unicast receive threads at once (up to half the launches of
#   secure.launch under load); so its profiles listen on no multicast socket and discover
#   their peers by unicast to these addresses (participant indexes 0-31 on each).
# Identities: robot arbiter interpret speech gesture glove display user cli, and for tests
#   intruder: a valid certificate whose permissions only let it read pbi/robot/capabilities
#   and write pbi/sim/obstacle (no primitive commands, no task requests).
# The signed documents are S/MIME (openssl smime -sign -text), as both vendors read them.
set -eu
if [ $# -ne 1 ]; then
    echo "usage: make-lab-pki.sh DIR" >&2
    exit 2
fi
command -v openssl >/dev/null || { echo "make-lab-pki.sh: openssl is not installed" >&2; exit 1; }
mkdir -p "$1"
DIR=$(cd "$1" && pwd)
mkdir -p "$DIR/fastdds" "$DIR/cyclone" "$DIR/env"
cd "$DIR"
umask 077

# Cyclone DDS's security plugins (Debian puts them in a private directory).
CYCLONE_SEC=${PBI_CYCLONE_SECURITY_LIBDIR:-}
if [ -z "$CYCLONE_SEC" ]; then
    for d in /usr/lib/*/libddsc0debian /usr/lib/*/ /usr/local/lib /usr/lib; do
        if [ -e "$d/libdds_security_auth.so" ]; then CYCLONE_SEC=${d%/}; break; fi
    done
fi

PEERS=${PBI_SECURE_PEERS:-127.0.0.1}
peer_locators=""
for peer in $PEERS; do
    peer_locators="$peer_locators<locator><udpv4><address>$peer</address></udpv4></locator>"
done

# ---- the CA ---------------------------------------------------------------------------
openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
openssl req -x509 -new -key ca.key -sha256 -days 3650 -subj "/C=DE/O=PBI Lab/CN=PBI Lab CA" \
    -out ca.pem 2>/dev/null

# ---- the topics each identity writes (pub) and reads (sub) ------------------------------
# From the services' READMEs and common/bus/include/bus/topics.hpp.
pub_robot="pbi/primitive/status pbi/robot/capabilities pbi/robot/state pbi/robot/map pbi/robot/path pbi/sim/truth"
sub_robot="pbi/primitive/command pbi/task/status pbi/sim/obstacle"
pub_arbiter="pbi/primitive/command pbi/program/command pbi/task/status"
sub_arbiter="pbi/task/request pbi/primitive/status pbi/robot/capabilities pbi/program/library"
pub_interpret="pbi/task/request pbi/interpretation pbi/program/library pbi/intention/suggestion pbi/intention/response pbi/intention/trellis"
sub_interpret="pbi/speech pbi/gesture pbi/program/command pbi/task/status pbi/primitive/status pbi/robot/state pbi/intention/suggestion pbi/intention/response"
pub_speech="pbi/speech"
sub_speech="pbi/audio"
pub_gesture="pbi/gesture"
sub_gesture="pbi/glove"
pub_glove="pbi/glove"
sub_glove=""
pub_display="pbi/task/request pbi/program/command pbi/intention/response"
sub_display="pbi/robot/state pbi/robot/map pbi/robot/path pbi/robot/capabilities pbi/task/status pbi/primitive/status pbi/speech pbi/gesture pbi/interpretation pbi/program/library pbi/intention/trellis pbi/intention/suggestion pbi/intention/response"
pub_user="pbi/audio pbi/glove pbi/sim/obstacle"
sub_user="pbi/robot/state pbi/task/status pbi/intention/suggestion"
# The operator's `pbi` (topic echo/list, record, program verbs): reads everything, writes
# only program commands (rename, delete, import).
pub_cli="pbi/program/command"
# Every topic by name: Cyclone DDS's matcher does not let "*" cover the '/' in topic names.
sub_cli="pbi/glove pbi/audio pbi/gesture pbi/speech pbi/task/request pbi/task/status pbi/primitive/command pbi/primitive/status pbi/robot/state pbi/robot/capabilities pbi/robot/map pbi/robot/path pbi/sim/obstacle pbi/sim/truth pbi/program/library pbi/program/command pbi/interpretation pbi/intention/suggestion pbi/intention/response pbi/intention/trellis"
pub_intruder="pbi/sim/obstacle"
sub_intruder="pbi/robot/capabilities"
IDS="robot arbiter interpret speech gesture glove display user cli intruder"

topics_xml() {
    [ -n "$1" ] || return 0
    printf '        <%s>\n          <topics>\n' "$2"
    for t in $1; do printf '            <topic>%s</topic>\n' "$t"; done
    printf '          </topics>\n          <partitions>\n            <partition>*</partition>\n          </partitions>\n        </%s>\n' "$2"
}

sign() {
    openssl smime -sign -in "$1" -text -out "$2" -signer ca.pem -inkey ca.key 2>/dev/null
}

# ---- governance ----------------------------------------------------------------------
cat > governance.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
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
sign governance.xml governance.p7s

# ---- one identity per service ----------------------------------------------------------
for id in $IDS; do
    openssl ecparam -name prime256v1 -genkey -noout -out "$id.key" 2>/dev/null
    openssl req -new -key "$id.key" -subj "/C=DE/O=PBI Lab/CN=pbi-$id" -out "$id.csr" 2>/dev/null
    openssl x509 -req -in "$id.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -days 3650 -sha256 \
        -out "$id.pem" 2>/dev/null
    rm -f "$id.csr"
    subject=$(openssl x509 -in "$id.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
    eval "pub=\$pub_$id; sub=\$sub_$id"
    # Every participant announces its endpoints' matches and reads the others' (the bus's
    # readiness proof, common/bus/src/match_board.hpp).
    pub="$pub pbi/bus/matches"; sub="$sub pbi/bus/matches"
    {
        cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="pbi-$id">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>2020-01-01T00:00:00</not_before>
        <not_after>2036-01-01T00:00:00</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>230</max></id_range>
        </domains>
XML
        topics_xml "$pub" publish
        topics_xml "$sub" subscribe
        cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
    } > "permissions-$id.xml"
    sign "permissions-$id.xml" "permissions-$id.p7s"

    cat > "fastdds/$id.xml" <<XML
<?xml version="1.0" encoding="UTF-8" ?>
<!-- pbi-$id with DDS-Security on Fast DDS: PKI-DH authentication, signed governance and
     permissions, AES-GCM; UDPv4 only (no shared memory, no data sharing), discovery by
     unicast to $PEERS and no multicast socket (the script's header says why). Made by
     deploy/dds/secure/make-lab-pki.sh. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pbi_udpv4</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="pbi_secure_$id" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>pbi_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>$peer_locators</initialPeersList>
          <metatrafficUnicastLocatorList><locator><udpv4><address>0.0.0.0</address></udpv4></locator></metatrafficUnicastLocatorList>
        </builtin>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://$DIR/ca.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://$DIR/$id.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://$DIR/$id.key</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://$DIR/ca.pem</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://$DIR/governance.p7s</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://$DIR/permissions-$id.p7s</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
    <data_writer profile_name="pbi_secure_writer" is_default_profile="true">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="pbi_secure_reader" is_default_profile="true">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
  </profiles>
</dds>
XML

    if [ -n "$CYCLONE_SEC" ]; then
        lib_auth="$CYCLONE_SEC/libdds_security_auth.so"
        lib_ac="$CYCLONE_SEC/libdds_security_ac.so"
        lib_crypto="$CYCLONE_SEC/libdds_security_crypto.so"
    else
        lib_auth=dds_security_auth lib_ac=dds_security_ac lib_crypto=dds_security_crypto
    fi
    cat > "cyclone/$id.xml" <<XML
<?xml version="1.0" encoding="UTF-8" ?>
<!-- pbi-$id with DDS-Security on Cyclone DDS (CYCLONEDDS_URI=file://$DIR/cyclone/$id.xml).
     Made by deploy/dds/secure/make-lab-pki.sh. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <!-- Fixed RTPS ports (7400 + 250 x domain and up), as Fast DDS: firewall rules and
         captures can name them; up to 100 participants per machine and domain. -->
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
    </Discovery>
    <Security>
      <Authentication>
        <Library path="$lib_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:$DIR/ca.pem</IdentityCA>
        <IdentityCertificate>file:$DIR/$id.pem</IdentityCertificate>
        <PrivateKey>file:$DIR/$id.key</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="$lib_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:$DIR/ca.pem</PermissionsCA>
        <Governance>file:$DIR/governance.p7s</Governance>
        <Permissions>file:$DIR/permissions-$id.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="$lib_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
XML
    printf 'FASTRTPS_DEFAULT_PROFILES_FILE=%s\nCYCLONEDDS_URI=file://%s\n' "$DIR/fastdds/$id.xml" "$DIR/cyclone/$id.xml" \
        > "env/$id.env"
done
rm -f ca.srl
chmod 644 ./*.pem ./*.xml ./*.p7s fastdds/*.xml cyclone/*.xml env/*.env
echo "make-lab-pki.sh: lab CA, governance and $(echo $IDS | wc -w) identities in $DIR"
