<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-made FCD for the interacttraj tests: 6 steps of 0.1 s on tiny.net.xml.
     car0 drives east on AB_0 at 10 m/s (front bumper x = 50 + t*10); car1 follows it;
     turner turns right from AB_0 through :B_0_0 (steps 2-4) into BD_1; lorry (vType lorry,
     vClass truck, no size given -> 7.1 x 2.4) drives north-west; ped0 walks south. -->
<fcd-export>
    <timestep time="0.00">
        <vehicle id="car0" x="50.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID=""/>
        <vehicle id="car1" x="40.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID="car0"/>
        <vehicle id="turner" x="98.00" y="-4.80" angle="90.00" type="car" speed="5.00" lane="AB_0" leaderID=""/>
        <person id="ped0" x="120.00" y="-8.00" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.00" edge="BD"/>
    </timestep>
    <timestep time="0.10">
        <vehicle id="car0" x="51.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID=""/>
        <vehicle id="car1" x="41.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID="car0"/>
        <vehicle id="turner" x="99.50" y="-4.80" angle="90.00" type="car" speed="5.00" lane="AB_0" leaderID=""/>
        <vehicle id="lorry" x="150.00" y="-1.60" angle="315.00" type="lorry" speed="2.00" lane="BC_1" leaderID=""/>
    </timestep>
    <timestep time="0.20">
        <vehicle id="car0" x="52.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID=""/>
        <vehicle id="car1" x="42.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID=""/>
        <vehicle id="turner" x="101.00" y="-6.00" angle="135.00" type="car" speed="5.00" lane=":B_0_0" leaderID=""/>
        <vehicle id="lorry" x="149.00" y="-0.60" angle="315.00" type="lorry" speed="2.00" lane="BC_1" leaderID=""/>
    </timestep>
    <timestep time="0.30">
        <vehicle id="car0" x="53.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID=""/>
        <vehicle id="car1" x="43.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_1" leaderID="car0"/>
        <vehicle id="turner" x="102.50" y="-7.00" angle="150.00" type="car" speed="5.00" lane=":B_0_0" leaderID=""/>
    </timestep>
    <timestep time="0.40">
        <vehicle id="car0" x="54.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID=""/>
        <vehicle id="car1" x="44.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_1" leaderID="car0"/>
        <vehicle id="turner" x="104.00" y="-9.00" angle="170.00" type="car" speed="5.00" lane=":B_0_0" leaderID=""/>
    </timestep>
    <timestep time="0.50">
        <vehicle id="car0" x="55.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_0" leaderID=""/>
        <vehicle id="car1" x="45.00" y="-4.80" angle="90.00" type="car" speed="10.00" lane="AB_1" leaderID="car0"/>
        <vehicle id="turner" x="104.80" y="-11.00" angle="180.00" type="car" speed="5.00" lane="BD_1" leaderID=""/>
    </timestep>
</fcd-export>
