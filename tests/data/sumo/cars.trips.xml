<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24 15:13:00.421038 by Eclipse SUMO randomTrips.py v1.29.0
<configuration>
    <net-file value="jam.net.xml"/>
    <output-trip-file value="cars.trips.xml"/>
    <prefix value="car"/>
    <trip-attributes value="departLane=&quot;best&quot; type=&quot;car&quot;"/>
    <fringe-factor value="100"/>
    <seed value="7"/>
    <end value="15.0"/>
    <period value="3.0"/>
</configuration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <trip id="car0" depart="0.00" from="ENE" to="CN" departLane="best" type="car"/>
    <trip id="car1" depart="3.00" from="SC" to="CN" departLane="best" type="car"/>
    <trip id="car2" depart="6.00" from="NC" to="CS" departLane="best" type="car"/>
    <trip id="car3" depart="9.00" from="EEEr" to="CW" departLane="best" type="car"/>
    <trip id="car4" depart="12.00" from="EEEr" to="CW" departLane="best" type="car"/>
</routes>
