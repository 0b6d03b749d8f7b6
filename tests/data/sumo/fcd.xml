<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24T15:13:00.859713+00:00 by Eclipse SUMO sumo 1.29.0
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

<fcd-export xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/fcd_file.xsd">
    <timestep time="0.00">
        <vehicle id="bike0" x="348.30" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="165.40" angle="180.00" type="car" speed="7.90"/>
        <person id="ped0" x="145.20" y="180.00" angle="180.00" type="DEFAULT_PEDTYPE" speed="0.00"/>
    </timestep>
    <timestep time="0.10">
        <vehicle id="bike0" x="347.66" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="164.61" angle="180.00" type="car" speed="7.88"/>
        <person id="ped0" x="145.20" y="179.88" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.20"/>
    </timestep>
    <timestep time="0.20">
        <vehicle id="bike0" x="347.02" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="car0" x="258.40" y="163.82" angle="180.00" type="car" speed="7.88"/>
        <person id="ped0" x="145.20" y="179.77" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="0.30">
        <vehicle id="bike0" x="346.37" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="163.04" angle="180.00" type="car" speed="7.87"/>
        <person id="ped0" x="145.20" y="179.67" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.05"/>
    </timestep>
    <timestep time="0.40">
        <vehicle id="bike0" x="345.73" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="162.26" angle="180.00" type="car" speed="7.80"/>
        <person id="ped0" x="145.20" y="179.54" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="0.50">
        <vehicle id="bike0" x="345.09" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="161.48" angle="180.00" type="car" speed="7.79"/>
        <person id="ped0" x="145.20" y="179.43" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.10"/>
    </timestep>
    <timestep time="0.60">
        <vehicle id="bike0" x="344.44" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="160.69" angle="180.00" type="car" speed="7.84"/>
        <person id="ped0" x="145.20" y="179.32" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="0.70">
        <vehicle id="bike0" x="343.80" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="159.91" angle="180.00" type="car" speed="7.86"/>
        <person id="ped0" x="145.20" y="179.21" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="0.80">
        <vehicle id="bike0" x="343.16" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="159.12" angle="180.00" type="car" speed="7.85"/>
        <person id="ped0" x="145.20" y="179.09" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="0.90">
        <vehicle id="bike0" x="342.51" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="158.33" angle="180.00" type="car" speed="7.88"/>
        <person id="ped0" x="145.20" y="178.97" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="1.00">
        <vehicle id="bike0" x="341.87" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="157.56" angle="180.00" type="car" speed="7.77"/>
        <person id="ped0" x="145.20" y="178.85" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
    </timestep>
    <timestep time="1.10">
        <vehicle id="bike0" x="341.22" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="156.78" angle="180.00" type="car" speed="7.80"/>
        <person id="ped0" x="145.20" y="178.73" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="1.20">
        <vehicle id="bike0" x="340.58" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="155.99" angle="180.00" type="car" speed="7.89"/>
        <person id="ped0" x="145.20" y="178.60" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
    </timestep>
    <timestep time="1.30">
        <vehicle id="bike0" x="339.94" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="car0" x="258.40" y="155.20" angle="180.00" type="car" speed="7.85"/>
        <person id="ped0" x="145.20" y="178.47" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="1.40">
        <vehicle id="bike0" x="339.29" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="154.42" angle="180.00" type="car" speed="7.82"/>
        <person id="ped0" x="145.20" y="178.35" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.17"/>
    </timestep>
    <timestep time="1.50">
        <vehicle id="bike0" x="338.65" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="153.65" angle="180.00" type="car" speed="7.77"/>
        <person id="ped0" x="145.20" y="178.25" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.07"/>
    </timestep>
    <timestep time="1.60">
        <vehicle id="bike0" x="338.01" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="152.86" angle="180.00" type="car" speed="7.85"/>
        <person id="ped0" x="145.20" y="178.13" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="1.70">
        <vehicle id="bike0" x="337.37" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="152.08" angle="180.00" type="car" speed="7.84"/>
        <person id="ped0" x="145.20" y="178.01" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="1.80">
        <vehicle id="bike0" x="336.73" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="151.30" angle="180.00" type="car" speed="7.79"/>
        <person id="ped0" x="145.20" y="177.89" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.26"/>
    </timestep>
    <timestep time="1.90">
        <vehicle id="bike0" x="336.08" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="150.52" angle="180.00" type="car" speed="7.81"/>
        <person id="ped0" x="145.20" y="177.78" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.11"/>
    </timestep>
    <timestep time="2.00">
        <vehicle id="bike0" x="335.44" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="149.73" angle="180.00" type="car" speed="7.87"/>
        <person id="ped0" x="145.20" y="177.66" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.12"/>
    </timestep>
    <timestep time="2.10">
        <vehicle id="bike0" x="334.80" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="148.95" angle="180.00" type="car" speed="7.82"/>
        <person id="ped0" x="145.20" y="177.54" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="2.20">
        <vehicle id="bike0" x="334.16" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="148.16" angle="180.00" type="car" speed="7.89"/>
        <person id="ped0" x="145.20" y="177.41" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="2.30">
        <vehicle id="bike0" x="333.51" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="147.37" angle="180.00" type="car" speed="7.90"/>
        <person id="ped0" x="145.20" y="177.30" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.04"/>
    </timestep>
    <timestep time="2.40">
        <vehicle id="bike0" x="332.87" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="146.58" angle="180.00" type="car" speed="7.87"/>
        <person id="ped0" x="145.20" y="177.19" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.11"/>
    </timestep>
    <timestep time="2.50">
        <vehicle id="bike0" x="332.23" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="145.80" angle="180.00" type="car" speed="7.86"/>
        <person id="ped0" x="145.20" y="177.08" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.08"/>
    </timestep>
    <timestep time="2.60">
        <vehicle id="bike0" x="331.59" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="145.01" angle="180.00" type="car" speed="7.84"/>
        <person id="ped0" x="145.20" y="176.98" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.05"/>
    </timestep>
    <timestep time="2.70">
        <vehicle id="bike0" x="330.94" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="144.23" angle="180.00" type="car" speed="7.79"/>
        <person id="ped0" x="145.20" y="176.86" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.24"/>
    </timestep>
    <timestep time="2.80">
        <vehicle id="bike0" x="330.29" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="143.46" angle="180.00" type="car" speed="7.77"/>
        <person id="ped0" x="145.20" y="176.73" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="2.90">
        <vehicle id="bike0" x="329.65" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="142.67" angle="180.00" type="car" speed="7.84"/>
        <person id="ped0" x="145.20" y="176.60" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="3.00">
        <vehicle id="bike0" x="329.01" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="141.88" angle="180.00" type="car" speed="7.90"/>
        <vehicle id="car1" x="151.60" y="4.60" angle="0.00" type="car" speed="13.89"/>
        <person id="ped0" x="145.20" y="176.50" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.04"/>
    </timestep>
    <timestep time="3.10">
        <vehicle id="bike0" x="328.37" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="141.09" angle="180.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="6.00" angle="0.00" type="car" speed="14.04"/>
        <person id="ped0" x="145.20" y="176.37" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="3.20">
        <vehicle id="bike0" x="327.73" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="140.31" angle="180.00" type="car" speed="7.80"/>
        <vehicle id="car1" x="151.60" y="7.43" angle="0.00" type="car" speed="14.25"/>
        <person id="ped0" x="145.20" y="176.26" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
    </timestep>
    <timestep time="3.30">
        <vehicle id="bike0" x="327.09" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="car0" x="258.40" y="139.53" angle="180.00" type="car" speed="7.84"/>
        <vehicle id="car1" x="151.60" y="8.88" angle="0.00" type="car" speed="14.49"/>
        <person id="ped0" x="145.20" y="176.14" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="3.40">
        <vehicle id="bike0" x="326.44" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="138.75" angle="180.00" type="car" speed="7.82"/>
        <vehicle id="car1" x="151.60" y="10.35" angle="0.00" type="car" speed="14.75"/>
        <person id="ped0" x="145.20" y="176.03" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="3.50">
        <vehicle id="bike0" x="325.80" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="137.97" angle="180.00" type="car" speed="7.78"/>
        <vehicle id="car1" x="151.60" y="11.83" angle="0.00" type="car" speed="14.79"/>
        <person id="ped0" x="145.20" y="175.91" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.16"/>
    </timestep>
    <timestep time="3.60">
        <vehicle id="bike0" x="325.15" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="137.18" angle="180.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="13.31" angle="0.00" type="car" speed="14.81"/>
        <person id="ped0" x="145.20" y="175.78" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="3.70">
        <vehicle id="bike0" x="324.51" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="car0" x="258.40" y="136.39" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="14.80" angle="0.00" type="car" speed="14.84"/>
        <person id="ped0" x="145.20" y="175.66" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
    </timestep>
    <timestep time="3.80">
        <vehicle id="bike0" x="323.87" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="135.61" angle="180.00" type="car" speed="7.86"/>
        <vehicle id="car1" x="151.60" y="16.28" angle="0.00" type="car" speed="14.87"/>
        <person id="ped0" x="145.20" y="175.53" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="3.90">
        <vehicle id="bike0" x="323.23" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="134.83" angle="180.00" type="car" speed="7.80"/>
        <vehicle id="car1" x="151.60" y="17.77" angle="0.00" type="car" speed="14.84"/>
        <person id="ped0" x="145.20" y="175.41" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.22"/>
    </timestep>
    <timestep time="4.00">
        <vehicle id="bike0" x="322.58" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="134.04" angle="180.00" type="car" speed="7.83"/>
        <vehicle id="car1" x="151.60" y="19.25" angle="0.00" type="car" speed="14.85"/>
        <person id="ped0" x="145.20" y="175.30" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.16"/>
    </timestep>
    <timestep time="4.10">
        <vehicle id="bike0" x="321.94" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="133.26" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="20.74" angle="0.00" type="car" speed="14.81"/>
        <person id="ped0" x="145.20" y="175.18" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="4.20">
        <vehicle id="bike0" x="321.30" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="car0" x="258.40" y="132.47" angle="180.00" type="car" speed="7.89"/>
        <vehicle id="car1" x="151.60" y="22.22" angle="0.00" type="car" speed="14.86"/>
        <person id="ped0" x="145.20" y="175.06" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.19"/>
    </timestep>
    <timestep time="4.30">
        <vehicle id="bike0" x="320.66" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="131.69" angle="180.00" type="car" speed="7.81"/>
        <vehicle id="car1" x="151.60" y="23.71" angle="0.00" type="car" speed="14.84"/>
        <person id="ped0" x="145.20" y="174.94" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.26"/>
    </timestep>
    <timestep time="4.40">
        <vehicle id="bike0" x="320.02" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="130.90" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="25.19" angle="0.00" type="car" speed="14.80"/>
        <person id="ped0" x="145.20" y="174.81" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="4.50">
        <vehicle id="bike0" x="319.38" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="car0" x="258.40" y="130.12" angle="180.00" type="car" speed="7.81"/>
        <vehicle id="car1" x="151.60" y="26.67" angle="0.00" type="car" speed="14.84"/>
        <person id="ped0" x="145.20" y="174.69" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.22"/>
    </timestep>
    <timestep time="4.60">
        <vehicle id="bike0" x="318.74" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="car0" x="258.40" y="129.33" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="28.15" angle="0.00" type="car" speed="14.85"/>
        <person id="ped0" x="145.20" y="174.58" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.04"/>
    </timestep>
    <timestep time="4.70">
        <vehicle id="bike0" x="318.09" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="128.55" angle="180.00" type="car" speed="7.81"/>
        <vehicle id="car1" x="151.60" y="29.64" angle="0.00" type="car" speed="14.83"/>
        <person id="ped0" x="145.20" y="174.46" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.20"/>
    </timestep>
    <timestep time="4.80">
        <vehicle id="bike0" x="317.45" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="127.76" angle="180.00" type="car" speed="7.85"/>
        <vehicle id="car1" x="151.60" y="31.11" angle="0.00" type="car" speed="14.77"/>
        <person id="ped0" x="145.20" y="174.34" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
    </timestep>
    <timestep time="4.90">
        <vehicle id="bike0" x="316.81" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="126.98" angle="180.00" type="car" speed="7.80"/>
        <vehicle id="car1" x="151.60" y="32.59" angle="0.00" type="car" speed="14.80"/>
        <person id="ped0" x="145.20" y="174.22" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
    </timestep>
    <timestep time="5.00">
        <vehicle id="bike0" x="316.16" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="126.20" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="34.08" angle="0.00" type="car" speed="14.86"/>
        <person id="ped0" x="145.20" y="174.10" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
    </timestep>
    <timestep time="5.10">
        <vehicle id="bike0" x="315.52" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="125.42" angle="180.00" type="car" speed="7.78"/>
        <vehicle id="car1" x="151.60" y="35.56" angle="0.00" type="car" speed="14.77"/>
        <person id="ped0" x="145.20" y="173.99" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="5.20">
        <vehicle id="bike0" x="314.88" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="124.63" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="37.04" angle="0.00" type="car" speed="14.81"/>
        <person id="ped0" x="145.20" y="173.87" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
    </timestep>
    <timestep time="5.30">
        <vehicle id="bike0" x="314.23" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="123.85" angle="180.00" type="car" speed="7.84"/>
        <vehicle id="car1" x="151.60" y="38.52" angle="0.00" type="car" speed="14.83"/>
        <person id="ped0" x="145.20" y="173.75" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.24"/>
    </timestep>
    <timestep time="5.40">
        <vehicle id="bike0" x="313.59" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="123.06" angle="180.00" type="car" speed="7.82"/>
        <vehicle id="car1" x="151.60" y="40.00" angle="0.00" type="car" speed="14.79"/>
        <person id="ped0" x="145.20" y="173.63" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.19"/>
    </timestep>
    <timestep time="5.50">
        <vehicle id="bike0" x="312.95" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="car0" x="258.40" y="122.28" angle="180.00" type="car" speed="7.86"/>
        <vehicle id="car1" x="151.60" y="41.48" angle="0.00" type="car" speed="14.84"/>
        <person id="ped0" x="145.20" y="173.51" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.16"/>
    </timestep>
    <timestep time="5.60">
        <vehicle id="bike0" x="312.30" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="121.49" angle="180.00" type="car" speed="7.89"/>
        <vehicle id="car1" x="151.60" y="42.97" angle="0.00" type="car" speed="14.82"/>
        <person id="ped0" x="145.20" y="173.41" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.04"/>
    </timestep>
    <timestep time="5.70">
        <vehicle id="bike0" x="311.66" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="car0" x="258.40" y="120.70" angle="180.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="44.45" angle="0.00" type="car" speed="14.88"/>
        <person id="ped0" x="145.20" y="173.30" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="5.80">
        <vehicle id="bike0" x="311.02" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="119.92" angle="180.00" type="car" speed="7.83"/>
        <vehicle id="car1" x="151.60" y="45.94" angle="0.00" type="car" speed="14.87"/>
        <person id="ped0" x="145.20" y="173.18" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.17"/>
    </timestep>
    <timestep time="5.90">
        <vehicle id="bike0" x="310.37" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="119.13" angle="180.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="47.43" angle="0.00" type="car" speed="14.86"/>
        <person id="ped0" x="145.20" y="173.05" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="6.00">
        <vehicle id="bike0" x="309.73" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="118.34" angle="180.00" type="car" speed="7.86"/>
        <vehicle id="car1" x="151.60" y="48.91" angle="0.00" type="car" speed="14.87"/>
        <vehicle id="car2" x="148.40" y="175.40" angle="180.00" type="car" speed="13.89"/>
        <person id="ped0" x="145.20" y="172.94" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.07"/>
    </timestep>
    <timestep time="6.10">
        <vehicle id="bike0" x="309.09" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="117.56" angle="180.00" type="car" speed="7.83"/>
        <vehicle id="car1" x="151.60" y="50.39" angle="0.00" type="car" speed="14.77"/>
        <vehicle id="car2" x="148.40" y="173.99" angle="180.00" type="car" speed="14.10"/>
        <person id="ped0" x="145.20" y="172.83" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="6.20">
        <vehicle id="bike0" x="308.45" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="116.77" angle="180.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="51.87" angle="0.00" type="car" speed="14.80"/>
        <vehicle id="car2" x="148.40" y="172.57" angle="180.00" type="car" speed="14.20"/>
        <person id="ped0" x="145.20" y="172.72" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.12"/>
    </timestep>
    <timestep time="6.30">
        <vehicle id="bike0" x="307.80" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="car0" x="258.40" y="115.99" angle="180.00" type="car" speed="7.89"/>
        <vehicle id="car1" x="151.60" y="53.35" angle="0.00" type="car" speed="14.77"/>
        <vehicle id="car2" x="148.40" y="171.15" angle="180.00" type="car" speed="14.18"/>
        <person id="ped0" x="145.20" y="172.59" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="6.40">
        <vehicle id="bike0" x="307.16" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="115.20" angle="180.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="54.83" angle="0.00" type="car" speed="14.80"/>
        <vehicle id="car2" x="148.40" y="169.72" angle="180.00" type="car" speed="14.28"/>
        <person id="ped0" x="145.20" y="172.48" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
    </timestep>
    <timestep time="6.50">
        <vehicle id="bike0" x="306.52" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="114.41" angle="180.00" type="car" speed="7.90"/>
        <vehicle id="car1" x="151.60" y="56.26" angle="0.00" type="car" speed="14.35"/>
        <vehicle id="car2" x="148.40" y="168.30" angle="180.00" type="car" speed="14.21"/>
        <person id="ped0" x="145.20" y="172.35" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="6.60">
        <vehicle id="bike0" x="305.87" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="113.62" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="57.65" angle="0.00" type="car" speed="13.90"/>
        <vehicle id="car2" x="148.40" y="166.88" angle="180.00" type="car" speed="14.20"/>
        <person id="ped0" x="145.20" y="172.22" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="6.70">
        <vehicle id="bike0" x="305.23" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="112.83" angle="180.00" type="car" speed="7.88"/>
        <vehicle id="car1" x="151.60" y="59.00" angle="0.00" type="car" speed="13.45"/>
        <vehicle id="car2" x="148.40" y="165.46" angle="180.00" type="car" speed="14.22"/>
        <person id="ped0" x="145.20" y="172.11" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.05"/>
    </timestep>
    <timestep time="6.80">
        <vehicle id="bike0" x="304.59" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="car0" x="258.40" y="112.05" angle="180.00" type="car" speed="7.84"/>
        <vehicle id="car1" x="151.60" y="60.30" angle="0.00" type="car" speed="13.05"/>
        <vehicle id="car2" x="148.40" y="164.04" angle="180.00" type="car" speed="14.22"/>
        <person id="ped0" x="145.20" y="172.01" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.05"/>
    </timestep>
    <timestep time="6.90">
        <vehicle id="bike0" x="303.94" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="car0" x="258.40" y="111.26" angle="180.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="61.56" angle="0.00" type="car" speed="12.60"/>
        <vehicle id="car2" x="148.40" y="162.61" angle="180.00" type="car" speed="14.28"/>
        <person id="ped0" x="145.20" y="171.90" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.04"/>
    </timestep>
    <timestep time="7.00">
        <vehicle id="bike0" x="303.30" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="1.70" y="85.20" angle="90.00" type="bike_bicycle" speed="4.90"/>
        <vehicle id="car0" x="258.40" y="110.47" angle="180.00" type="car" speed="7.90"/>
        <vehicle id="car1" x="151.60" y="62.78" angle="0.00" type="car" speed="12.15"/>
        <vehicle id="car2" x="148.40" y="161.19" angle="180.00" type="car" speed="14.24"/>
        <person id="ped1" x="350.00" y="93.52" angle="90.00" type="DEFAULT_PEDTYPE" speed="0.00"/>
        <person id="ped0" x="145.20" y="171.79" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.15"/>
    </timestep>
    <timestep time="7.10">
        <vehicle id="bike0" x="302.66" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="2.18" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="258.40" y="109.68" angle="180.00" type="car" speed="7.89"/>
        <vehicle id="car1" x="151.60" y="63.95" angle="0.00" type="car" speed="11.70"/>
        <vehicle id="car2" x="148.40" y="159.76" angle="180.00" type="car" speed="14.28"/>
        <person id="ped1" x="266.56" y="86.86" angle="293.43" type="DEFAULT_PEDTYPE" speed="1.39"/>
        <person id="ped0" x="145.20" y="171.68" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.08"/>
    </timestep>
    <timestep time="7.20">
        <vehicle id="bike0" x="302.01" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="2.67" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="258.40" y="108.90" angle="180.00" type="car" speed="7.77"/>
        <vehicle id="car1" x="151.60" y="65.07" angle="0.00" type="car" speed="11.26"/>
        <vehicle id="car2" x="148.40" y="158.33" angle="180.00" type="car" speed="14.29"/>
        <person id="ped1" x="266.41" y="86.92" angle="291.86" type="DEFAULT_PEDTYPE" speed="1.50"/>
        <person id="ped0" x="145.20" y="171.56" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="7.30">
        <vehicle id="bike0" x="301.37" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="3.16" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="258.40" y="108.12" angle="180.00" type="car" speed="7.82"/>
        <vehicle id="car1" x="151.60" y="66.16" angle="0.00" type="car" speed="10.81"/>
        <vehicle id="car2" x="148.40" y="156.90" angle="180.00" type="car" speed="14.29"/>
        <person id="ped1" x="266.27" y="86.98" angle="292.75" type="DEFAULT_PEDTYPE" speed="1.44"/>
        <person id="ped0" x="145.20" y="171.43" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
    </timestep>
    <timestep time="7.40">
        <vehicle id="bike0" x="300.73" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="3.64" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="258.40" y="107.34" angle="180.00" type="car" speed="7.82"/>
        <vehicle id="car1" x="151.60" y="67.19" angle="0.00" type="car" speed="10.36"/>
        <vehicle id="car2" x="148.40" y="155.47" angle="180.00" type="car" speed="14.24"/>
        <person id="ped1" x="266.12" y="87.04" angle="292.79" type="DEFAULT_PEDTYPE" speed="1.43"/>
        <person id="ped0" x="145.20" y="171.32" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.12"/>
    </timestep>
    <timestep time="7.50">
        <vehicle id="bike0" x="300.09" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="4.13" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="258.40" y="106.59" angle="180.00" type="car" speed="7.54"/>
        <vehicle id="car1" x="151.60" y="68.18" angle="0.00" type="car" speed="9.91"/>
        <vehicle id="car2" x="148.40" y="154.06" angle="180.00" type="car" speed="14.19"/>
        <person id="ped1" x="265.99" y="87.10" angle="294.86" type="DEFAULT_PEDTYPE" speed="1.30"/>
        <person id="ped0" x="145.20" y="171.20" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
    </timestep>
    <timestep time="7.60">
        <vehicle id="bike0" x="299.45" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="4.62" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="258.40" y="105.88" angle="180.00" type="car" speed="7.09"/>
        <vehicle id="car1" x="151.60" y="69.13" angle="0.00" type="car" speed="9.46"/>
        <vehicle id="car2" x="148.40" y="152.63" angle="180.00" type="car" speed="14.26"/>
        <person id="ped1" x="264.66" y="88.44" angle="24.49" type="DEFAULT_PEDTYPE" speed="1.32"/>
        <person id="ped0" x="145.20" y="171.08" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.26"/>
    </timestep>
    <timestep time="7.70">
        <vehicle id="bike0" x="298.81" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="5.11" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="258.40" y="105.21" angle="180.00" type="car" speed="6.64"/>
        <vehicle id="car1" x="151.60" y="70.03" angle="0.00" type="car" speed="9.01"/>
        <vehicle id="car2" x="148.40" y="151.21" angle="180.00" type="car" speed="14.22"/>
        <person id="ped1" x="264.72" y="88.56" angle="25.64" type="DEFAULT_PEDTYPE" speed="1.26"/>
        <person id="ped0" x="145.20" y="170.96" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.17"/>
    </timestep>
    <timestep time="7.80">
        <vehicle id="bike0" x="298.16" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="5.59" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="258.40" y="104.59" angle="180.00" type="car" speed="6.26"/>
        <vehicle id="car1" x="151.60" y="70.88" angle="0.00" type="car" speed="8.56"/>
        <vehicle id="car2" x="148.40" y="149.78" angle="180.00" type="car" speed="14.28"/>
        <person id="ped1" x="264.78" y="88.71" angle="22.51" type="DEFAULT_PEDTYPE" speed="1.45"/>
        <person id="ped0" x="145.20" y="170.83" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="7.90">
        <vehicle id="bike0" x="297.52" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="6.08" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="258.40" y="103.94" angle="180.00" type="car" speed="6.52"/>
        <vehicle id="car1" x="151.60" y="71.70" angle="0.00" type="car" speed="8.11"/>
        <vehicle id="car2" x="148.40" y="148.36" angle="180.00" type="car" speed="14.21"/>
        <person id="ped1" x="264.84" y="88.85" angle="23.46" type="DEFAULT_PEDTYPE" speed="1.39"/>
        <person id="ped0" x="145.20" y="170.73" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.06"/>
    </timestep>
    <timestep time="8.00">
        <vehicle id="bike0" x="296.88" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="6.56" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="258.40" y="103.26" angle="180.00" type="car" speed="6.78"/>
        <vehicle id="car1" x="151.60" y="72.46" angle="0.00" type="car" speed="7.66"/>
        <vehicle id="car2" x="148.40" y="146.94" angle="180.00" type="car" speed="14.22"/>
        <person id="ped1" x="264.90" y="88.99" angle="22.54" type="DEFAULT_PEDTYPE" speed="1.45"/>
        <person id="ped0" x="145.20" y="170.60" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
    </timestep>
    <timestep time="8.10">
        <vehicle id="bike0" x="296.24" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="7.05" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="258.40" y="102.55" angle="180.00" type="car" speed="7.04"/>
        <vehicle id="car1" x="151.60" y="73.18" angle="0.00" type="car" speed="7.21"/>
        <vehicle id="car2" x="148.40" y="145.51" angle="180.00" type="car" speed="14.30"/>
        <person id="ped1" x="264.94" y="89.12" angle="16.22" type="DEFAULT_PEDTYPE" speed="1.28"/>
        <person id="ped0" x="145.20" y="170.49" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.12"/>
    </timestep>
    <timestep time="8.20">
        <vehicle id="bike0" x="295.60" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="7.54" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="258.40" y="101.82" angle="180.00" type="car" speed="7.30"/>
        <vehicle id="car1" x="151.60" y="73.86" angle="0.00" type="car" speed="6.76"/>
        <vehicle id="car2" x="148.40" y="144.08" angle="180.00" type="car" speed="14.30"/>
        <person id="ped1" x="264.94" y="89.26" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.38"/>
        <person id="ped0" x="145.20" y="170.37" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="8.30">
        <vehicle id="bike0" x="294.96" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="8.02" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="258.40" y="101.13" angle="180.00" type="car" speed="6.95"/>
        <vehicle id="car1" x="151.60" y="74.49" angle="0.00" type="car" speed="6.31"/>
        <vehicle id="car2" x="148.40" y="142.66" angle="180.00" type="car" speed="14.18"/>
        <person id="ped1" x="264.94" y="89.40" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.44"/>
        <person id="ped0" x="145.20" y="170.25" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.16"/>
    </timestep>
    <timestep time="8.40">
        <vehicle id="bike0" x="294.31" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="8.51" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="258.40" y="100.48" angle="180.00" type="car" speed="6.50"/>
        <vehicle id="car1" x="151.60" y="75.07" angle="0.00" type="car" speed="5.86"/>
        <vehicle id="car2" x="148.40" y="141.24" angle="180.00" type="car" speed="14.21"/>
        <person id="ped1" x="264.94" y="89.54" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.34"/>
        <person id="ped0" x="145.20" y="170.14" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.15"/>
    </timestep>
    <timestep time="8.50">
        <vehicle id="bike0" x="293.67" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="9.00" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="258.33" y="99.88" angle="180.87" type="car" speed="6.05"/>
        <vehicle id="car1" x="151.60" y="75.62" angle="0.00" type="car" speed="5.41"/>
        <vehicle id="car2" x="148.40" y="139.82" angle="180.00" type="car" speed="14.19"/>
        <person id="ped1" x="264.94" y="89.69" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.50"/>
        <person id="ped0" x="145.20" y="170.02" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="8.60">
        <vehicle id="bike0" x="293.03" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="9.49" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="258.26" y="99.29" angle="181.85" type="car" speed="5.93"/>
        <vehicle id="car1" x="151.60" y="76.11" angle="0.00" type="car" speed="4.96"/>
        <vehicle id="car2" x="148.40" y="138.40" angle="180.00" type="car" speed="14.18"/>
        <person id="ped1" x="264.94" y="89.81" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
        <person id="ped0" x="145.20" y="169.91" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.04"/>
    </timestep>
    <timestep time="8.70">
        <vehicle id="bike0" x="292.38" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="9.97" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="258.18" y="98.70" angle="182.83" type="car" speed="5.96"/>
        <vehicle id="car1" x="151.60" y="76.56" angle="0.00" type="car" speed="4.51"/>
        <vehicle id="car2" x="148.40" y="136.97" angle="180.00" type="car" speed="14.27"/>
        <person id="ped1" x="264.94" y="89.95" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.37"/>
        <person id="ped0" x="145.20" y="169.80" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="8.80">
        <vehicle id="bike0" x="291.74" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="10.46" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="258.10" y="98.11" angle="183.82" type="car" speed="5.94"/>
        <vehicle id="car1" x="151.60" y="76.97" angle="0.00" type="car" speed="4.06"/>
        <vehicle id="car2" x="148.40" y="135.54" angle="180.00" type="car" speed="14.30"/>
        <person id="ped1" x="264.94" y="90.09" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.39"/>
        <person id="ped0" x="145.20" y="169.70" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.05"/>
    </timestep>
    <timestep time="8.90">
        <vehicle id="bike0" x="291.10" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="10.95" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="257.87" y="97.56" angle="186.86" type="car" speed="6.04"/>
        <vehicle id="car1" x="151.60" y="77.33" angle="0.00" type="car" speed="3.61"/>
        <vehicle id="car2" x="148.40" y="134.12" angle="180.00" type="car" speed="14.28"/>
        <person id="ped1" x="264.94" y="90.21" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
        <person id="ped0" x="145.20" y="169.59" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.06"/>
    </timestep>
    <timestep time="9.00">
        <vehicle id="bike0" x="290.45" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="11.44" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="257.58" y="97.04" angle="190.67" type="car" speed="5.97"/>
        <vehicle id="car1" x="151.60" y="77.64" angle="0.00" type="car" speed="3.16"/>
        <vehicle id="car2" x="148.40" y="132.70" angle="180.00" type="car" speed="14.17"/>
        <vehicle id="car3" x="345.40" y="91.60" angle="270.00" type="car" speed="6.45"/>
        <person id="ped1" x="264.94" y="90.34" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
        <person id="ped0" x="145.20" y="169.48" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="9.10">
        <vehicle id="bike0" x="289.81" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="11.92" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="257.29" y="96.51" angle="194.55" type="car" speed="6.03"/>
        <vehicle id="car1" x="151.60" y="77.92" angle="0.00" type="car" speed="2.71"/>
        <vehicle id="car2" x="148.40" y="131.27" angle="180.00" type="car" speed="14.28"/>
        <vehicle id="car3" x="344.74" y="91.60" angle="270.00" type="car" speed="6.60"/>
        <person id="ped1" x="264.94" y="90.48" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.41"/>
        <person id="ped0" x="145.20" y="169.37" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.05"/>
    </timestep>
    <timestep time="9.20">
        <vehicle id="bike0" x="289.17" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="12.41" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="256.92" y="96.07" angle="199.40" type="car" speed="5.93"/>
        <vehicle id="car1" x="151.60" y="78.14" angle="0.00" type="car" speed="2.26"/>
        <vehicle id="car2" x="148.40" y="129.85" angle="180.00" type="car" speed="14.22"/>
        <vehicle id="car3" x="344.06" y="91.60" angle="270.00" type="car" speed="6.75"/>
        <person id="ped1" x="264.94" y="90.61" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.34"/>
        <person id="ped0" x="145.20" y="169.24" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
    </timestep>
    <timestep time="9.30">
        <vehicle id="bike0" x="288.52" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="12.90" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="256.42" y="95.74" angle="205.94" type="car" speed="6.03"/>
        <vehicle id="car1" x="151.60" y="78.32" angle="0.00" type="car" speed="1.81"/>
        <vehicle id="car2" x="148.40" y="128.42" angle="180.00" type="car" speed="14.26"/>
        <vehicle id="car3" x="343.36" y="91.60" angle="270.00" type="car" speed="7.00"/>
        <person id="ped1" x="264.94" y="90.75" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.35"/>
        <person id="ped0" x="145.20" y="169.12" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.24"/>
    </timestep>
    <timestep time="9.40">
        <vehicle id="bike0" x="287.88" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="13.38" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="255.92" y="95.40" angle="212.62" type="car" speed="6.01"/>
        <vehicle id="car1" x="151.60" y="78.46" angle="0.00" type="car" speed="1.36"/>
        <vehicle id="car2" x="148.40" y="127.00" angle="180.00" type="car" speed="14.22"/>
        <vehicle id="car3" x="342.64" y="91.60" angle="270.00" type="car" speed="7.26"/>
        <person id="ped1" x="264.94" y="90.87" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.22"/>
        <person id="ped0" x="145.20" y="168.99" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="9.50">
        <vehicle id="bike0" x="287.24" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="13.86" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="255.40" y="95.13" angle="219.85" type="car" speed="5.94"/>
        <vehicle id="car1" x="151.60" y="78.55" angle="0.00" type="car" speed="0.91"/>
        <vehicle id="car2" x="148.40" y="125.58" angle="180.00" type="car" speed="14.23"/>
        <vehicle id="car3" x="341.89" y="91.60" angle="270.00" type="car" speed="7.52"/>
        <person id="ped1" x="264.94" y="91.00" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
        <person id="ped0" x="145.20" y="168.87" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="9.60">
        <vehicle id="bike0" x="286.60" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="14.35" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="254.80" y="95.04" angle="228.96" type="car" speed="6.03"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.46"/>
        <vehicle id="car2" x="148.40" y="124.15" angle="180.00" type="car" speed="14.30"/>
        <vehicle id="car3" x="341.11" y="91.60" angle="270.00" type="car" speed="7.73"/>
        <person id="ped1" x="264.94" y="91.12" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
        <person id="ped0" x="145.20" y="168.75" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.19"/>
    </timestep>
    <timestep time="9.70">
        <vehicle id="bike0" x="285.96" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="14.84" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="254.21" y="94.94" angle="236.16" type="car" speed="6.05"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.04"/>
        <vehicle id="car2" x="148.40" y="122.74" angle="180.00" type="car" speed="14.03"/>
        <vehicle id="car3" x="340.32" y="91.60" angle="270.00" type="car" speed="7.90"/>
        <person id="ped1" x="264.94" y="91.26" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.34"/>
        <person id="ped0" x="145.20" y="168.63" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.22"/>
    </timestep>
    <timestep time="9.80">
        <vehicle id="bike0" x="285.32" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="15.32" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="253.62" y="94.85" angle="243.19" type="car" speed="5.94"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="121.38" angle="180.00" type="car" speed="13.63"/>
        <vehicle id="car3" x="339.51" y="91.60" angle="270.00" type="car" speed="8.16"/>
        <person id="ped1" x="264.94" y="91.39" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.33"/>
        <person id="ped0" x="145.20" y="168.52" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.08"/>
    </timestep>
    <timestep time="9.90">
        <vehicle id="bike0" x="284.68" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="15.81" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="253.02" y="94.80" angle="250.60" type="car" speed="6.01"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="120.06" angle="180.00" type="car" speed="13.18"/>
        <vehicle id="car3" x="338.67" y="91.60" angle="270.00" type="car" speed="8.41"/>
        <person id="ped1" x="264.94" y="91.51" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.22"/>
        <person id="ped0" x="145.20" y="168.40" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.20"/>
    </timestep>
    <timestep time="10.00">
        <vehicle id="bike0" x="284.03" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="16.29" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="252.41" y="94.80" angle="255.56" type="car" speed="6.16"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="118.79" angle="180.00" type="car" speed="12.73"/>
        <vehicle id="car3" x="337.81" y="91.60" angle="270.00" type="car" speed="8.55"/>
        <person id="ped1" x="265.95" y="92.56" angle="90.00" type="DEFAULT_PEDTYPE" speed="1.32"/>
        <person id="ped0" x="145.20" y="168.28" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.22"/>
    </timestep>
    <timestep time="10.10">
        <vehicle id="bike0" x="283.39" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="16.78" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="251.78" y="94.80" angle="260.27" type="car" speed="6.31"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="117.56" angle="180.00" type="car" speed="12.28"/>
        <vehicle id="car3" x="336.94" y="91.60" angle="270.00" type="car" speed="8.71"/>
        <person id="ped1" x="266.09" y="92.56" angle="90.00" type="DEFAULT_PEDTYPE" speed="1.42"/>
        <person id="ped0" x="145.20" y="168.16" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.15"/>
    </timestep>
    <timestep time="10.20">
        <vehicle id="bike0" x="282.74" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="17.27" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="251.13" y="94.80" angle="264.98" type="car" speed="6.44"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="116.38" angle="180.00" type="car" speed="11.83"/>
        <vehicle id="car3" x="336.05" y="91.60" angle="270.00" type="car" speed="8.86"/>
        <person id="ped1" x="266.23" y="92.56" angle="90.00" type="DEFAULT_PEDTYPE" speed="1.42"/>
        <person id="ped0" x="145.20" y="168.04" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.26"/>
    </timestep>
    <timestep time="10.30">
        <vehicle id="bike0" x="282.10" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="17.75" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="250.47" y="94.80" angle="266.69" type="car" speed="6.62"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="115.24" angle="180.00" type="car" speed="11.38"/>
        <vehicle id="car3" x="335.15" y="91.60" angle="270.00" type="car" speed="9.04"/>
        <person id="ped1" x="266.38" y="92.56" angle="90.00" type="DEFAULT_PEDTYPE" speed="1.46"/>
        <person id="ped0" x="145.20" y="167.93" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="10.40">
        <vehicle id="bike0" x="281.45" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="18.24" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="249.79" y="94.80" angle="268.04" type="car" speed="6.82"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="114.15" angle="180.00" type="car" speed="10.93"/>
        <vehicle id="car3" x="334.23" y="91.60" angle="270.00" type="car" speed="9.22"/>
        <person id="ped1" x="266.53" y="92.56" angle="90.00" type="DEFAULT_PEDTYPE" speed="1.50"/>
        <person id="ped0" x="145.20" y="167.80" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
    </timestep>
    <timestep time="10.50">
        <vehicle id="bike0" x="280.81" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="18.72" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="249.08" y="94.80" angle="269.44" type="car" speed="7.06"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="113.10" angle="180.00" type="car" speed="10.48"/>
        <vehicle id="car3" x="333.28" y="91.60" angle="270.00" type="car" speed="9.46"/>
        <person id="ped1" x="266.66" y="92.56" angle="90.00" type="DEFAULT_PEDTYPE" speed="1.38"/>
        <person id="ped0" x="145.20" y="167.70" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.04"/>
    </timestep>
    <timestep time="10.60">
        <vehicle id="bike0" x="280.17" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="19.21" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="248.35" y="94.80" angle="270.00" type="car" speed="7.29"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="112.09" angle="180.00" type="car" speed="10.03"/>
        <vehicle id="car3" x="332.32" y="91.60" angle="270.00" type="car" speed="9.64"/>
        <person id="ped1" x="349.90" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.39"/>
        <person id="ped0" x="145.20" y="167.59" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="10.70">
        <vehicle id="bike0" x="279.53" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="19.69" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="247.61" y="94.80" angle="270.00" type="car" speed="7.49"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="111.14" angle="180.00" type="car" speed="9.58"/>
        <vehicle id="car3" x="331.33" y="91.60" angle="270.00" type="car" speed="9.90"/>
        <person id="ped1" x="349.76" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.42"/>
        <person id="ped0" x="145.20" y="167.46" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.24"/>
    </timestep>
    <timestep time="10.80">
        <vehicle id="bike0" x="278.89" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="20.18" y="85.20" angle="90.00" type="bike_bicycle" speed="4.90"/>
        <vehicle id="car0" x="246.84" y="94.80" angle="270.00" type="car" speed="7.64"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="110.22" angle="180.00" type="car" speed="9.13"/>
        <vehicle id="car3" x="330.32" y="91.60" angle="270.00" type="car" speed="10.12"/>
        <person id="ped1" x="349.60" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.50"/>
        <person id="ped0" x="145.20" y="167.34" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="10.90">
        <vehicle id="bike0" x="278.24" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="20.67" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="246.05" y="94.80" angle="270.00" type="car" speed="7.87"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="109.36" angle="180.00" type="car" speed="8.68"/>
        <vehicle id="car3" x="329.28" y="91.60" angle="270.00" type="car" speed="10.35"/>
        <person id="ped1" x="349.46" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.45"/>
        <person id="ped0" x="145.20" y="167.23" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.08"/>
    </timestep>
    <timestep time="11.00">
        <vehicle id="bike0" x="277.60" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="21.16" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="245.24" y="94.80" angle="270.00" type="car" speed="8.09"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="108.53" angle="180.00" type="car" speed="8.23"/>
        <vehicle id="car3" x="328.23" y="91.60" angle="270.00" type="car" speed="10.54"/>
        <person id="ped1" x="349.33" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
        <person id="ped0" x="145.20" y="167.12" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.11"/>
    </timestep>
    <timestep time="11.10">
        <vehicle id="bike0" x="276.96" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="21.64" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="244.41" y="94.80" angle="270.00" type="car" speed="8.34"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="107.75" angle="180.00" type="car" speed="7.78"/>
        <vehicle id="car3" x="327.15" y="91.60" angle="270.00" type="car" speed="10.74"/>
        <person id="ped1" x="349.20" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
        <person id="ped0" x="145.20" y="167.01" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.10"/>
    </timestep>
    <timestep time="11.20">
        <vehicle id="bike0" x="276.32" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="22.13" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="243.56" y="94.80" angle="270.00" type="car" speed="8.47"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="107.02" angle="180.00" type="car" speed="7.33"/>
        <vehicle id="car3" x="326.07" y="91.60" angle="270.00" type="car" speed="10.88"/>
        <person id="ped1" x="349.07" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.32"/>
        <person id="ped0" x="145.20" y="166.90" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="11.30">
        <vehicle id="bike0" x="275.68" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="22.62" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="242.70" y="94.80" angle="270.00" type="car" speed="8.67"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="106.33" angle="180.00" type="car" speed="6.88"/>
        <vehicle id="car3" x="324.95" y="91.60" angle="270.00" type="car" speed="11.12"/>
        <person id="ped1" x="348.95" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
        <person id="ped0" x="145.20" y="166.77" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
    </timestep>
    <timestep time="11.40">
        <vehicle id="bike0" x="275.03" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="23.10" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="241.82" y="94.80" angle="270.00" type="car" speed="8.80"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="105.69" angle="180.00" type="car" speed="6.43"/>
        <vehicle id="car3" x="323.83" y="91.60" angle="270.00" type="car" speed="11.28"/>
        <person id="ped1" x="348.82" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.31"/>
        <person id="ped0" x="145.20" y="166.65" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.20"/>
    </timestep>
    <timestep time="11.50">
        <vehicle id="bike0" x="274.39" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="23.59" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="240.91" y="94.80" angle="270.00" type="car" speed="9.06"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="105.09" angle="180.00" type="car" speed="5.98"/>
        <vehicle id="car3" x="322.68" y="91.60" angle="270.00" type="car" speed="11.44"/>
        <person id="ped1" x="348.69" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
        <person id="ped0" x="145.20" y="166.52" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.26"/>
    </timestep>
    <timestep time="11.60">
        <vehicle id="bike0" x="273.75" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="24.08" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="239.98" y="94.80" angle="270.00" type="car" speed="9.29"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="104.54" angle="180.00" type="car" speed="5.53"/>
        <vehicle id="car3" x="321.52" y="91.60" angle="270.00" type="car" speed="11.60"/>
        <person id="ped1" x="348.57" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
        <person id="ped0" x="145.20" y="166.42" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.07"/>
    </timestep>
    <timestep time="11.70">
        <vehicle id="bike0" x="273.10" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="24.57" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="239.03" y="94.80" angle="270.00" type="car" speed="9.54"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="104.03" angle="180.00" type="car" speed="5.08"/>
        <vehicle id="car3" x="320.35" y="91.60" angle="270.00" type="car" speed="11.75"/>
        <person id="ped1" x="348.43" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.37"/>
        <person id="ped0" x="145.20" y="166.30" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
    </timestep>
    <timestep time="11.80">
        <vehicle id="bike0" x="272.46" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="25.06" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="238.05" y="94.80" angle="270.00" type="car" speed="9.75"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="103.57" angle="180.00" type="car" speed="4.63"/>
        <vehicle id="car3" x="319.15" y="91.60" angle="270.00" type="car" speed="11.94"/>
        <person id="ped1" x="348.28" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.48"/>
        <person id="ped0" x="145.20" y="166.18" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="11.90">
        <vehicle id="bike0" x="271.82" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="25.54" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="237.06" y="94.80" angle="270.00" type="car" speed="9.92"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="103.15" angle="180.00" type="car" speed="4.18"/>
        <vehicle id="car3" x="317.93" y="91.60" angle="270.00" type="car" speed="12.19"/>
        <person id="ped1" x="348.14" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.40"/>
        <person id="ped0" x="145.20" y="166.05" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.28"/>
    </timestep>
    <timestep time="12.00">
        <vehicle id="bike0" x="271.18" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="26.03" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="236.05" y="94.80" angle="270.00" type="car" speed="10.15"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="102.77" angle="180.00" type="car" speed="3.73"/>
        <vehicle id="car3" x="316.70" y="91.60" angle="270.00" type="car" speed="12.34"/>
        <vehicle id="car4" x="345.40" y="91.60" angle="270.00" type="car" speed="9.37"/>
        <person id="ped1" x="348.01" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.31"/>
        <person id="ped0" x="145.20" y="165.93" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="12.10">
        <vehicle id="bike0" x="270.54" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="26.52" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="235.01" y="94.80" angle="270.00" type="car" speed="10.40"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="102.45" angle="180.00" type="car" speed="3.28"/>
        <vehicle id="car3" x="315.44" y="91.60" angle="270.00" type="car" speed="12.56"/>
        <vehicle id="car4" x="344.45" y="91.60" angle="270.00" type="car" speed="9.53"/>
        <person id="ped1" x="347.88" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.31"/>
        <person id="ped0" x="145.20" y="165.81" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="12.20">
        <vehicle id="bike0" x="269.89" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="27.01" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="233.94" y="94.80" angle="270.00" type="car" speed="10.62"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="102.16" angle="180.00" type="car" speed="2.83"/>
        <vehicle id="car3" x="314.17" y="91.60" angle="270.00" type="car" speed="12.77"/>
        <vehicle id="car4" x="343.47" y="91.60" angle="270.00" type="car" speed="9.76"/>
        <person id="ped1" x="347.75" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.33"/>
        <person id="ped0" x="145.20" y="165.70" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.10"/>
    </timestep>
    <timestep time="12.30">
        <vehicle id="bike0" x="269.25" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="27.49" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="232.86" y="94.80" angle="270.00" type="car" speed="10.81"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="101.92" angle="180.00" type="car" speed="2.38"/>
        <vehicle id="car3" x="312.88" y="91.60" angle="270.00" type="car" speed="12.91"/>
        <vehicle id="car4" x="342.47" y="91.60" angle="270.00" type="car" speed="9.96"/>
        <person id="ped1" x="347.61" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.42"/>
        <person id="ped0" x="145.20" y="165.59" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
    </timestep>
    <timestep time="12.40">
        <vehicle id="bike0" x="268.60" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="27.98" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="231.76" y="94.80" angle="270.00" type="car" speed="11.02"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="101.73" angle="180.00" type="car" speed="1.93"/>
        <vehicle id="car3" x="311.57" y="91.60" angle="270.00" type="car" speed="13.10"/>
        <vehicle id="car4" x="341.46" y="91.60" angle="270.00" type="car" speed="10.13"/>
        <person id="ped1" x="347.47" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.34"/>
        <person id="ped0" x="145.20" y="165.48" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.06"/>
    </timestep>
    <timestep time="12.50">
        <vehicle id="bike0" x="267.96" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="28.47" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="230.64" y="94.80" angle="270.00" type="car" speed="11.22"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="101.58" angle="180.00" type="car" speed="1.49"/>
        <vehicle id="car3" x="310.24" y="91.60" angle="270.00" type="car" speed="13.31"/>
        <vehicle id="car4" x="340.43" y="91.60" angle="270.00" type="car" speed="10.32"/>
        <person id="ped1" x="347.34" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.39"/>
        <person id="ped0" x="145.20" y="165.36" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.17"/>
    </timestep>
    <timestep time="12.60">
        <vehicle id="bike0" x="267.32" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="28.95" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="229.50" y="94.80" angle="270.00" type="car" speed="11.36"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="101.48" angle="180.00" type="car" speed="1.05"/>
        <vehicle id="car3" x="308.89" y="91.60" angle="270.00" type="car" speed="13.44"/>
        <vehicle id="car4" x="339.38" y="91.60" angle="270.00" type="car" speed="10.52"/>
        <person id="ped1" x="347.21" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
        <person id="ped0" x="145.20" y="165.24" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.26"/>
    </timestep>
    <timestep time="12.70">
        <vehicle id="bike0" x="266.68" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="29.44" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="228.35" y="94.80" angle="270.00" type="car" speed="11.55"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="101.42" angle="180.00" type="car" speed="0.60"/>
        <vehicle id="car3" x="307.52" y="91.60" angle="270.00" type="car" speed="13.67"/>
        <vehicle id="car4" x="338.30" y="91.60" angle="270.00" type="car" speed="10.74"/>
        <person id="ped1" x="347.09" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
        <person id="ped0" x="145.20" y="165.13" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.11"/>
    </timestep>
    <timestep time="12.80">
        <vehicle id="bike0" x="266.03" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="29.92" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="227.17" y="94.80" angle="270.00" type="car" speed="11.79"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="101.40" angle="180.00" type="car" speed="0.15"/>
        <vehicle id="car3" x="306.14" y="91.60" angle="270.00" type="car" speed="13.81"/>
        <vehicle id="car4" x="337.22" y="91.60" angle="270.00" type="car" speed="10.89"/>
        <person id="ped1" x="346.96" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
        <person id="ped0" x="145.20" y="165.02" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.10"/>
    </timestep>
    <timestep time="12.90">
        <vehicle id="bike0" x="265.39" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="30.41" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="225.97" y="94.80" angle="270.00" type="car" speed="11.97"/>
        <vehicle id="car1" x="151.60" y="78.60" angle="0.00" type="car" speed="0.00"/>
        <vehicle id="car2" x="148.40" y="101.40" angle="180.00" type="car" speed="0.00"/>
        <vehicle id="car3" x="304.74" y="91.60" angle="270.00" type="car" speed="14.05"/>
        <vehicle id="car4" x="336.11" y="91.60" angle="270.00" type="car" speed="11.05"/>
        <person id="ped1" x="346.82" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.44"/>
        <person id="ped0" x="145.20" y="164.90" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.15"/>
    </timestep>
    <timestep time="13.00">
        <vehicle id="bike0" x="264.75" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="30.90" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="224.75" y="94.80" angle="270.00" type="car" speed="12.21"/>
        <vehicle id="car1" x="151.60" y="78.62" angle="0.00" type="car" speed="0.25"/>
        <vehicle id="car2" x="148.40" y="101.38" angle="180.00" type="car" speed="0.25"/>
        <vehicle id="car3" x="303.31" y="91.60" angle="270.00" type="car" speed="14.29"/>
        <vehicle id="car4" x="334.98" y="91.60" angle="270.00" type="car" speed="11.27"/>
        <person id="ped1" x="346.67" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.43"/>
        <person id="ped0" x="145.20" y="164.79" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.09"/>
    </timestep>
    <timestep time="13.10">
        <vehicle id="bike0" x="264.11" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="31.38" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="223.50" y="94.80" angle="270.00" type="car" speed="12.47"/>
        <vehicle id="car1" x="151.60" y="78.67" angle="0.00" type="car" speed="0.50"/>
        <vehicle id="car2" x="148.40" y="101.33" angle="180.00" type="car" speed="0.49"/>
        <vehicle id="car3" x="301.86" y="91.60" angle="270.00" type="car" speed="14.48"/>
        <vehicle id="car4" x="333.84" y="91.60" angle="270.00" type="car" speed="11.45"/>
        <person id="ped1" x="346.52" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.49"/>
        <person id="ped0" x="145.20" y="164.68" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.17"/>
    </timestep>
    <timestep time="13.20">
        <vehicle id="bike0" x="263.47" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="31.87" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="222.23" y="94.80" angle="270.00" type="car" speed="12.70"/>
        <vehicle id="car1" x="151.60" y="78.75" angle="0.00" type="car" speed="0.72"/>
        <vehicle id="car2" x="148.40" y="101.25" angle="180.00" type="car" speed="0.74"/>
        <vehicle id="car3" x="300.40" y="91.60" angle="270.00" type="car" speed="14.67"/>
        <vehicle id="car4" x="332.67" y="91.60" angle="270.00" type="car" speed="11.64"/>
        <person id="ped1" x="346.39" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
        <person id="ped0" x="145.20" y="164.56" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.16"/>
    </timestep>
    <timestep time="13.30">
        <vehicle id="bike0" x="262.82" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="32.36" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="car0" x="220.94" y="94.80" angle="270.00" type="car" speed="12.96"/>
        <vehicle id="car1" x="151.60" y="78.84" angle="0.00" type="car" speed="0.96"/>
        <vehicle id="car2" x="148.40" y="101.15" angle="180.00" type="car" speed="0.98"/>
        <vehicle id="car3" x="298.95" y="91.60" angle="270.00" type="car" speed="14.44"/>
        <vehicle id="car4" x="331.49" y="91.60" angle="270.00" type="car" speed="11.86"/>
        <person id="ped1" x="346.25" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.47"/>
        <person id="ped0" x="145.20" y="164.44" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
    </timestep>
    <timestep time="13.40">
        <vehicle id="bike0" x="262.18" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="32.84" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="219.62" y="94.80" angle="270.00" type="car" speed="13.16"/>
        <vehicle id="car1" x="151.60" y="78.96" angle="0.00" type="car" speed="1.18"/>
        <vehicle id="car2" x="148.40" y="101.03" angle="180.00" type="car" speed="1.24"/>
        <vehicle id="car3" x="297.53" y="91.60" angle="270.00" type="car" speed="14.18"/>
        <vehicle id="car4" x="330.28" y="91.60" angle="270.00" type="car" speed="12.11"/>
        <person id="ped1" x="346.11" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.37"/>
        <person id="ped0" x="145.20" y="164.31" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="13.50">
        <vehicle id="bike0" x="261.54" y="91.60" angle="270.00" type="bike_bicycle" speed="6.42"/>
        <vehicle id="bike1" x="33.33" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="car0" x="218.31" y="94.80" angle="270.00" type="car" speed="13.10"/>
        <vehicle id="car1" x="151.60" y="79.10" angle="0.00" type="car" speed="1.43"/>
        <vehicle id="car2" x="148.40" y="100.88" angle="180.00" type="car" speed="1.50"/>
        <vehicle id="car3" x="296.13" y="91.60" angle="270.00" type="car" speed="14.06"/>
        <vehicle id="car4" x="329.06" y="91.60" angle="270.00" type="car" speed="12.22"/>
        <person id="ped1" x="345.97" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.45"/>
        <person id="ped0" x="145.20" y="164.19" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
    </timestep>
    <timestep time="13.60">
        <vehicle id="bike0" x="260.89" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="33.81" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="car0" x="217.00" y="94.80" angle="270.00" type="car" speed="13.12"/>
        <vehicle id="car1" x="151.60" y="79.27" angle="0.00" type="car" speed="1.68"/>
        <vehicle id="car2" x="148.40" y="100.71" angle="180.00" type="car" speed="1.74"/>
        <vehicle id="car3" x="294.74" y="91.60" angle="270.00" type="car" speed="13.86"/>
        <vehicle id="car4" x="327.84" y="91.60" angle="270.00" type="car" speed="12.20"/>
        <person id="ped1" x="345.84" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.24"/>
        <person id="ped0" x="145.20" y="164.06" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.29"/>
    </timestep>
    <timestep time="13.70">
        <vehicle id="bike0" x="260.25" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="34.30" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="car0" x="215.69" y="94.80" angle="270.00" type="car" speed="13.14"/>
        <vehicle id="car1" x="151.60" y="79.46" angle="0.00" type="car" speed="1.93"/>
        <vehicle id="car2" x="148.40" y="100.51" angle="180.00" type="car" speed="1.93"/>
        <vehicle id="car3" x="293.37" y="91.60" angle="270.00" type="car" speed="13.67"/>
        <vehicle id="car4" x="326.62" y="91.60" angle="270.00" type="car" speed="12.17"/>
        <person id="ped1" x="345.71" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.36"/>
        <person id="ped0" x="145.20" y="163.95" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
    </timestep>
    <timestep time="13.80">
        <vehicle id="bike0" x="259.61" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="34.79" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="car0" x="214.37" y="94.80" angle="270.00" type="car" speed="13.13"/>
        <vehicle id="car1" x="151.60" y="79.68" angle="0.00" type="car" speed="2.18"/>
        <vehicle id="car2" x="148.40" y="100.30" angle="180.00" type="car" speed="2.16"/>
        <vehicle id="car3" x="292.02" y="91.60" angle="270.00" type="car" speed="13.53"/>
        <vehicle id="car4" x="325.40" y="91.60" angle="270.00" type="car" speed="12.22"/>
        <person id="ped1" x="345.57" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.34"/>
        <person id="ped0" x="145.20" y="163.83" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.21"/>
    </timestep>
    <timestep time="13.90">
        <vehicle id="bike0" x="258.97" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="35.27" y="85.20" angle="90.00" type="bike_bicycle" speed="4.85"/>
        <vehicle id="car0" x="213.06" y="94.80" angle="270.00" type="car" speed="13.15"/>
        <vehicle id="car1" x="151.60" y="79.92" angle="0.00" type="car" speed="2.34"/>
        <vehicle id="car2" x="148.40" y="100.06" angle="180.00" type="car" speed="2.41"/>
        <vehicle id="car3" x="290.69" y="91.60" angle="270.00" type="car" speed="13.32"/>
        <vehicle id="car4" x="324.18" y="91.60" angle="270.00" type="car" speed="12.17"/>
        <person id="ped1" x="345.44" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.30"/>
        <person id="ped0" x="145.20" y="163.71" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.16"/>
    </timestep>
    <timestep time="14.00">
        <vehicle id="bike0" x="258.33" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="35.76" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="bike2" x="151.60" y="1.70" angle="0.00" type="bike_bicycle" speed="4.69"/>
        <vehicle id="car0" x="211.74" y="94.80" angle="270.00" type="car" speed="13.15"/>
        <vehicle id="car1" x="151.60" y="80.17" angle="0.00" type="car" speed="2.51"/>
        <vehicle id="car2" x="148.40" y="99.80" angle="180.00" type="car" speed="2.60"/>
        <vehicle id="car3" x="289.37" y="91.60" angle="270.00" type="car" speed="13.14"/>
        <vehicle id="car4" x="322.96" y="91.60" angle="270.00" type="car" speed="12.23"/>
        <person id="ped2" x="146.48" y="79.60" angle="0.00" type="DEFAULT_PEDTYPE" speed="0.00"/>
        <person id="ped1" x="345.30" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.46"/>
        <person id="ped0" x="145.20" y="163.60" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.06"/>
    </timestep>
    <timestep time="14.10">
        <vehicle id="bike0" x="257.69" y="91.60" angle="270.00" type="bike_bicycle" speed="6.43"/>
        <vehicle id="bike1" x="36.25" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="bike2" x="151.60" y="2.16" angle="0.00" type="bike_bicycle" speed="4.63"/>
        <vehicle id="car0" x="210.43" y="94.80" angle="270.00" type="car" speed="13.08"/>
        <vehicle id="car1" x="151.60" y="80.44" angle="0.00" type="car" speed="2.70"/>
        <vehicle id="car2" x="148.40" y="99.52" angle="180.00" type="car" speed="2.78"/>
        <vehicle id="car3" x="288.08" y="91.60" angle="270.00" type="car" speed="12.90"/>
        <vehicle id="car4" x="321.74" y="91.60" angle="270.00" type="car" speed="12.17"/>
        <person id="ped2" x="146.84" y="79.72" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.22"/>
        <person id="ped1" x="345.16" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.38"/>
        <person id="ped0" x="145.20" y="163.48" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
    </timestep>
    <timestep time="14.20">
        <vehicle id="bike0" x="257.05" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="36.73" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="bike2" x="151.60" y="2.63" angle="0.00" type="bike_bicycle" speed="4.65"/>
        <vehicle id="car0" x="209.13" y="94.80" angle="270.00" type="car" speed="13.07"/>
        <vehicle id="car1" x="151.60" y="80.72" angle="0.00" type="car" speed="2.85"/>
        <vehicle id="car2" x="148.40" y="99.22" angle="180.00" type="car" speed="3.03"/>
        <vehicle id="car3" x="286.80" y="91.60" angle="270.00" type="car" speed="12.82"/>
        <vehicle id="car4" x="320.52" y="91.60" angle="270.00" type="car" speed="12.16"/>
        <person id="ped2" x="146.84" y="79.84" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
        <person id="ped1" x="345.01" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.45"/>
        <person id="ped0" x="145.20" y="163.36" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.15"/>
    </timestep>
    <timestep time="14.30">
        <vehicle id="bike0" x="256.40" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="37.22" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="bike2" x="151.60" y="3.10" angle="0.00" type="bike_bicycle" speed="4.68"/>
        <vehicle id="car0" x="207.81" y="94.80" angle="270.00" type="car" speed="13.14"/>
        <vehicle id="car1" x="151.60" y="81.03" angle="0.00" type="car" speed="3.05"/>
        <vehicle id="car2" x="148.40" y="98.89" angle="180.00" type="car" speed="3.27"/>
        <vehicle id="car3" x="285.54" y="91.60" angle="270.00" type="car" speed="12.65"/>
        <vehicle id="car4" x="319.31" y="91.60" angle="270.00" type="car" speed="12.16"/>
        <person id="ped2" x="146.84" y="79.95" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
        <person id="ped1" x="344.86" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.48"/>
        <person id="ped0" x="145.20" y="163.24" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
    </timestep>
    <timestep time="14.40">
        <vehicle id="bike0" x="255.76" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="37.71" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="bike2" x="151.60" y="3.56" angle="0.00" type="bike_bicycle" speed="4.64"/>
        <vehicle id="car0" x="206.50" y="94.80" angle="270.00" type="car" speed="13.09"/>
        <vehicle id="car1" x="151.60" y="81.36" angle="0.00" type="car" speed="3.30"/>
        <vehicle id="car2" x="148.40" y="98.54" angle="180.00" type="car" speed="3.51"/>
        <vehicle id="car3" x="284.30" y="91.60" angle="270.00" type="car" speed="12.42"/>
        <vehicle id="car4" x="318.09" y="91.60" angle="270.00" type="car" speed="12.18"/>
        <person id="ped2" x="146.84" y="80.08" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.31"/>
        <person id="ped1" x="344.73" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.30"/>
        <person id="ped0" x="145.20" y="163.13" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.14"/>
    </timestep>
    <timestep time="14.50">
        <vehicle id="bike0" x="255.12" y="91.60" angle="270.00" type="bike_bicycle" speed="6.44"/>
        <vehicle id="bike1" x="38.19" y="85.20" angle="90.00" type="bike_bicycle" speed="4.86"/>
        <vehicle id="bike2" x="151.60" y="4.03" angle="0.00" type="bike_bicycle" speed="4.64"/>
        <vehicle id="car0" x="205.19" y="94.80" angle="270.00" type="car" speed="13.16"/>
        <vehicle id="car1" x="151.60" y="81.71" angle="0.00" type="car" speed="3.52"/>
        <vehicle id="car2" x="148.40" y="98.16" angle="180.00" type="car" speed="3.74"/>
        <vehicle id="car3" x="283.06" y="91.60" angle="270.00" type="car" speed="12.34"/>
        <vehicle id="car4" x="316.87" y="91.60" angle="270.00" type="car" speed="12.22"/>
        <person id="ped2" x="146.84" y="80.20" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.15"/>
        <person id="ped1" x="344.61" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.23"/>
        <person id="ped0" x="145.20" y="163.00" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
    <timestep time="14.60">
        <vehicle id="bike0" x="254.47" y="91.60" angle="270.00" type="bike_bicycle" speed="6.45"/>
        <vehicle id="bike1" x="38.68" y="85.20" angle="90.00" type="bike_bicycle" speed="4.84"/>
        <vehicle id="bike2" x="151.60" y="4.49" angle="0.00" type="bike_bicycle" speed="4.64"/>
        <vehicle id="car0" x="203.88" y="94.80" angle="270.00" type="car" speed="13.09"/>
        <vehicle id="car1" x="151.60" y="82.08" angle="0.00" type="car" speed="3.68"/>
        <vehicle id="car2" x="148.40" y="97.76" angle="180.00" type="car" speed="3.98"/>
        <vehicle id="car3" x="281.85" y="91.60" angle="270.00" type="car" speed="12.11"/>
        <vehicle id="car4" x="315.65" y="91.60" angle="270.00" type="car" speed="12.17"/>
        <person id="ped2" x="146.84" y="80.32" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.17"/>
        <person id="ped1" x="344.47" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.42"/>
        <person id="ped0" x="145.20" y="162.89" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
    </timestep>
    <timestep time="14.70">
        <vehicle id="bike0" x="253.83" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="39.16" y="85.20" angle="90.00" type="bike_bicycle" speed="4.88"/>
        <vehicle id="bike2" x="151.60" y="4.96" angle="0.00" type="bike_bicycle" speed="4.68"/>
        <vehicle id="car0" x="202.57" y="94.80" angle="270.00" type="car" speed="13.14"/>
        <vehicle id="car1" x="151.60" y="82.46" angle="0.00" type="car" speed="3.86"/>
        <vehicle id="car2" x="148.40" y="97.35" angle="180.00" type="car" speed="4.20"/>
        <vehicle id="car3" x="280.65" y="91.60" angle="270.00" type="car" speed="12.04"/>
        <vehicle id="car4" x="314.44" y="91.60" angle="270.00" type="car" speed="12.15"/>
        <person id="ped2" x="146.84" y="80.45" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.36"/>
        <person id="ped1" x="344.35" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.24"/>
        <person id="ped0" x="145.20" y="162.78" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.13"/>
    </timestep>
    <timestep time="14.80">
        <vehicle id="bike0" x="253.19" y="91.60" angle="270.00" type="bike_bicycle" speed="6.40"/>
        <vehicle id="bike1" x="39.65" y="85.20" angle="90.00" type="bike_bicycle" speed="4.87"/>
        <vehicle id="bike2" x="151.60" y="5.42" angle="0.00" type="bike_bicycle" speed="4.64"/>
        <vehicle id="car0" x="201.26" y="94.80" angle="270.00" type="car" speed="13.09"/>
        <vehicle id="car1" x="151.60" y="82.87" angle="0.00" type="car" speed="4.03"/>
        <vehicle id="car2" x="148.40" y="96.91" angle="180.00" type="car" speed="4.35"/>
        <vehicle id="car3" x="279.47" y="91.60" angle="270.00" type="car" speed="11.79"/>
        <vehicle id="car4" x="313.22" y="91.60" angle="270.00" type="car" speed="12.18"/>
        <person id="ped2" x="146.84" y="80.57" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.17"/>
        <person id="ped1" x="344.20" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.44"/>
        <person id="ped0" x="145.20" y="162.66" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.18"/>
    </timestep>
    <timestep time="14.90">
        <vehicle id="bike0" x="252.55" y="91.60" angle="270.00" type="bike_bicycle" speed="6.41"/>
        <vehicle id="bike1" x="40.14" y="85.20" angle="90.00" type="bike_bicycle" speed="4.89"/>
        <vehicle id="bike2" x="151.60" y="5.89" angle="0.00" type="bike_bicycle" speed="4.69"/>
        <vehicle id="car0" x="199.95" y="94.80" angle="270.00" type="car" speed="13.07"/>
        <vehicle id="car1" x="151.60" y="83.29" angle="0.00" type="car" speed="4.22"/>
        <vehicle id="car2" x="148.40" y="96.46" angle="180.00" type="car" speed="4.50"/>
        <vehicle id="car3" x="278.30" y="91.60" angle="270.00" type="car" speed="11.72"/>
        <vehicle id="car4" x="312.01" y="91.60" angle="270.00" type="car" speed="12.13"/>
        <person id="ped2" x="146.84" y="80.70" angle="0.00" type="DEFAULT_PEDTYPE" speed="1.27"/>
        <person id="ped1" x="344.08" y="87.12" angle="270.00" type="DEFAULT_PEDTYPE" speed="1.24"/>
        <person id="ped0" x="145.20" y="162.53" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.25"/>
    </timestep>
</fcd-export>
