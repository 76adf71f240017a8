<?xml version="1.0" encoding="UTF-8" ?>
<!-- PBI across machines with Cyclone DDS: UDP on the LAN interface (eth0 here: edit to the
     machine's, e.g. enp3s0), multicast discovery. Use with
       CYCLONEDDS_URI=file://$PWD/deploy/dds/cyclonedds.xml
     on every host (deploy/dds/README.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0" multicast="true" />
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
  </Domain>
</CycloneDDS>
