<?xml version="1.0" encoding="UTF-8" ?>
<!-- PBI across machines with Fast DDS and a discovery server, for networks without
     multicast: every PBI process is a CLIENT of the server at 10.77.0.1:11811 (edit the
     address to the machine that runs it), UDPv4 only. Start the server there with
       fast-discovery-server -i 0 -l 10.77.0.1 -p 11811
     (server id 0 has the GUID prefix below) and on every host
       FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/fastdds-discovery-client.xml
     (deploy/dds/README.md). 10.77.0.1 is host h1 of tests/e2e/multihost. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pbi_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="pbi_discovery_client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>pbi_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>10.77.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="pbi_writer" is_default_profile="true">
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="pbi_reader" is_default_profile="true">
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
