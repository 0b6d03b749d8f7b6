<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24 15:13:00.669093 by Eclipse SUMO randomTrips.py v1.29.0
<configuration>
    <net-file value="jam.net.xml"/>
    <output-trip-file value="bikes.trips.xml"/>
    <prefix value="bike"/>
    <vehicle-class value="bicycle"/>
    <fringe-factor value="100"/>
    <seed value="8"/>
    <end value="15.0"/>
    <period value="7.0"/>
</configuration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="bike_bicycle" vClass="bicycle"/>
    <trip id="bike0" depart="0.00" from="EEEr" to="CS" type="bike_bicycle"/>
    <trip id="bike1" depart="7.00" from="WC" to="CS" type="bike_bicycle"/>
    <trip id="bike2" depart="14.00" from="SC" to="CW" type="bike_bicycle"/>
</routes>
