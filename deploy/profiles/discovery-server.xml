<?xml version="1.0" encoding="UTF-8"?>
<!-- The Discovery Server's profile: `fast-discovery-server -x discovery-server.xml -i 0 -l ADDR -p PORT`
     (systemd/gtamp-discovery.service). Its lease of 3 s (announced every second) is what
     clients, master and workers hold it to: killed, it is dropped by them within 3 s, after
     which they ping its address every 250 ms (clientAnnouncementPeriod in gtamp.xml) and
     register again, endpoints included, as soon as it is back. With Fast DDS's default lease
     (20 s) a server restarted sooner than that is taken for the old one, is never told the
     master's endpoints, and new clients find no master until the old lease runs out. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="gtamp_discovery_server" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
