<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-made lane-change output (sumo option lanechange-output) for tiny.fcd.xml: car1 moves left (AB_0 -> AB_1) at 0.3 s. -->
<lanechanges>
    <change id="car1" type="car" time="0.30" from="AB_0" to="AB_1" dir="1" speed="10.00" pos="43.00" reason="speedGain" leaderGap="None" leaderSecureGap="None" leaderSpeed="None" followerGap="None" followerSecureGap="None" followerSpeed="None" origLeaderGap="None" origLeaderSecureGap="None" origLeaderSpeed="None"/>
</lanechanges>
