<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24T15:13:00.860828+00:00 by Eclipse SUMO sumo 1.29.0
<sumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/sumoConfiguration.xsd">

    <input>
        <net-file value="jam.net.xml"/>
        <route-files value="cars.trips.xml,bikes.trips.xml,peds.trips.xml"/>
        <additional-files value="types.add.xml,tls.add.xml"/>
    </input>

    <output>
        <fcd-output value="fcd.xml"/>
        <fcd-output.attributes value="x,y,angle,type,speed"/>
    </output>

    <time>
        <end value="15"/>
        <step-length value="0.1"/>
    </time>

    <report>
        <no-step-log value="true"/>
    </report>

    <random_number>
        <seed value="42"/>
    </random_number>

</sumoConfiguration>
-->

<tlsStates xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/tlsstates_file.xsd">
    <tlsState time="0.00" id="C" programID="0" phase="0" state="rrrGGGgrrrGGGgrrr"/>
    <tlsState time="8.00" id="C" programID="0" phase="1" state="rrryyyyrrryyyyrrr"/>
    <tlsState time="13.00" id="C" programID="0" phase="2" state="GGgrrrrGGgrrrrrrr"/>
</tlsStates>
