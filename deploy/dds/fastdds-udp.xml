<?xml version="1.0" encoding="UTF-8" ?>
<!-- PBI across machines with Fast DDS: UDPv4 only, multicast discovery (SIMPLE, on
     239.255.0.1). Without this file PBI also declares shared memory, which on one machine
     would carry the traffic around the network. Use with
       FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/fastdds-udp.xml
     on every host (deploy/dds/README.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pbi_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="pbi_udp_multicast" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>pbi_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- No data sharing either: samples go through the UDP transport. -->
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
