<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24 15:13:00.747099 by Eclipse SUMO randomTrips.py v1.29.0
<configuration>
    <net-file value="jam.net.xml"/>
    <output-trip-file value="peds.trips.xml"/>
    <persons value="True"/>
    <prefix value="ped"/>
    <fringe-factor value="100"/>
    <seed value="9"/>
    <end value="15.0"/>
    <period value="7.0"/>
</configuration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <person id="ped0" depart="0.00">
        <walk from="NC" to="CS"/>
    </person>
    <person id="ped1" depart="7.00">
        <walk from="EEEr" to="EEE"/>
    </person>
    <person id="ped2" depart="14.00">
        <walk from="CS" to="CW"/>
    </person>
</routes>
