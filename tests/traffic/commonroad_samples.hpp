#pragma once
/// Small hand-written CommonRoad scenarios (2018b and 2020a) for the reader, lane and fuzz
/// tests: a two-lanelet road with an opposite lane, one dynamic and one static obstacle,
/// one planning problem; the 2020a one adds speed signs and an environment obstacle.
#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

namespace safeset::traffic::testing {

inline constexpr std::string_view kScenario2018b = R"(<?xml version="1.0" encoding="utf-8"?>
<commonRoad benchmarkID="TEST_Mini-1_1_T-1" commonRoadVersion="2018b" date="2018-10-26" author="safeset" affiliation="test" source="hand-written" tags="urban" timeStepSize="0.1">
  <lanelet id="1">
    <leftBound>
      <point><x>0</x><y>2</y></point>
      <point><x>10</x><y>2</y></point>
      <lineMarking>dashed</lineMarking>
    </leftBound>
    <rightBound>
      <point><x>0</x><y>-2</y></point>
      <point><x>10</x><y>-2</y></point>
    </rightBound>
    <successor ref="2"/>
    <adjacentLeft ref="3" drivingDir="opposite"/>
    <speedLimit>13.89</speedLimit>
  </lanelet>
  <lanelet id="2">
    <leftBound>
      <point><x>10</x><y>2</y></point>
      <point><x>15</x><y>2</y></point>
      <point><x>20</x><y>2</y></point>
    </leftBound>
    <rightBound>
      <point><x>10</x><y>-2</y></point>
      <point><x>15</x><y>-2</y></point>
      <point><x>20</x><y>-2</y></point>
    </rightBound>
    <predecessor ref="1"/>
    <speedLimit>20</speedLimit>
  </lanelet>
  <lanelet id="3">
    <leftBound>
      <point><x>10</x><y>2</y></point>
      <point><x>0</x><y>2</y></point>
    </leftBound>
    <rightBound>
      <point><x>10</x><y>6</y></point>
      <point><x>0</x><y>6</y></point>
    </rightBound>
    <adjacentLeft ref="1" drivingDir="opposite"/>
  </lanelet>
  <obstacle id="10">
    <role>dynamic</role>
    <type>car</type>
    <shape>
      <rectangle><length>4.5</length><width>2</width></rectangle>
    </shape>
    <initialState>
      <position><point><x>2</x><y>0</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>10</exact></velocity>
      <acceleration><exact>0.5</exact></acceleration>
    </initialState>
    <trajectory>
      <state>
        <position><point><x>3</x><y>0</y></point></position>
        <orientation><exact>0.01</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>10.05</exact></velocity>
      </state>
      <state>
        <position><point><x>4</x><y>0</y></point></position>
        <orientation><exact>0.02</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>10.1</exact></velocity>
      </state>
    </trajectory>
  </obstacle>
  <obstacle id="11">
    <role>static</role>
    <type>parkedVehicle</type>
    <shape>
      <circle><radius>1</radius></circle>
      <polygon>
        <point><x>0</x><y>0</y></point>
        <point><x>0</x><y>1</y></point>
        <point><x>1</x><y>0</y></point>
      </polygon>
    </shape>
    <initialState>
      <position><point><x>15</x><y>1</y></point></position>
      <orientation><exact>3.14</exact></orientation>
      <time><exact>0</exact></time>
    </initialState>
  </obstacle>
  <planningProblem id="20">
    <initialState>
      <position><point><x>1</x><y>-1</y></point></position>
      <velocity><exact>8</exact></velocity>
      <orientation><exact>0</exact></orientation>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
      <time><exact>0</exact></time>
    </initialState>
    <goalState>
      <position><lanelet ref="2"/></position>
      <time><intervalStart>10</intervalStart><intervalEnd>20</intervalEnd></time>
      <velocity><intervalStart>5</intervalStart><intervalEnd>9</intervalEnd></velocity>
    </goalState>
    <goalState>
      <position>
        <rectangle><length>4</length><width>2</width><orientation>0.5</orientation><center><x>18</x><y>0</y></center></rectangle>
      </position>
      <time><intervalStart>15</intervalStart><intervalEnd>30</intervalEnd></time>
      <orientation><intervalStart>-0.2</intervalStart><intervalEnd>0.2</intervalEnd></orientation>
    </goalState>
  </planningProblem>
</commonRoad>
)";

inline constexpr std::string_view kScenario2020a = R"(<?xml version='1.0' encoding='UTF-8'?>
<commonRoad timeStepSize="0.2" commonRoadVersion="2020a" author="safeset" affiliation="test" source="hand-written" benchmarkID="TEST_Mini-2_1_T-1" date="2020-08-23">
  <location>
    <geoNameId>2790101</geoNameId>
    <gpsLatitude>50.59833</gpsLatitude>
    <gpsLongitude>4.32443</gpsLongitude>
  </location>
  <scenarioTags>
    <critical/>
  </scenarioTags>
  <lanelet id="1">
    <leftBound>
      <point><x>0</x><y>2</y></point>
      <point><x>10</x><y>2</y></point>
    </leftBound>
    <rightBound>
      <point><x>0</x><y>-2</y></point>
      <point><x>10</x><y>-2</y></point>
      <lineMarking>solid</lineMarking>
    </rightBound>
    <successor ref="2"/>
    <laneletType>urban</laneletType>
    <trafficSignRef ref="100"/>
  </lanelet>
  <lanelet id="2">
    <leftBound>
      <point><x>10</x><y>2</y><z>0.5</z></point>
      <point><x>20</x><y>2</y></point>
    </leftBound>
    <rightBound>
      <point><x>10</x><y>-2</y></point>
      <point><x>20</x><y>-2</y></point>
    </rightBound>
    <predecessor ref="1"/>
    <laneletType>urban</laneletType>
    <laneletType>intersection</laneletType>
    <trafficSignRef ref="100"/>
    <trafficSignRef ref="101"/>
    <trafficSignRef ref="102"/>
    <trafficLightRef ref="200"/>
  </lanelet>
  <trafficSign id="100">
    <trafficSignElement>
      <trafficSignID>274</trafficSignID>
      <additionalValue>8.333333333333334</additionalValue>
    </trafficSignElement>
    <position><point><x>0</x><y>-3</y></point></position>
    <virtual>false</virtual>
  </trafficSign>
  <trafficSign id="101">
    <trafficSignElement>
      <trafficSignID>R2-1</trafficSignID>
      <additionalValue>15.6464</additionalValue>
    </trafficSignElement>
    <virtual>true</virtual>
  </trafficSign>
  <trafficSign id="102">
    <trafficSignElement>
      <trafficSignID>206</trafficSignID>
    </trafficSignElement>
  </trafficSign>
  <trafficLight id="200">
    <cycle>
      <cycleElement><duration>10</duration><color>red</color></cycleElement>
    </cycle>
  </trafficLight>
  <staticObstacle id="30">
    <type>parkedVehicle</type>
    <shape><rectangle><length>4</length><width>1.8</width></rectangle></shape>
    <initialState>
      <position><point><x>18</x><y>1</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
    </initialState>
  </staticObstacle>
  <dynamicObstacle id="31">
    <type>bicycle</type>
    <shape><rectangle><length>1.8</length><width>0.6</width></rectangle></shape>
    <initialState>
      <position><point><x>1</x><y>-1</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>4</exact></velocity>
    </initialState>
    <initialSignalState>
      <time><exact>0</exact></time>
      <indicatorLeft>false</indicatorLeft>
    </initialSignalState>
    <trajectory>
      <state>
        <position><point><x>1.8</x><y>-1</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>4</exact></velocity>
        <yawRate><exact>0</exact></yawRate>
      </state>
    </trajectory>
  </dynamicObstacle>
  <environmentObstacle id="32">
    <type>building</type>
    <shape>
      <polygon>
        <point><x>30</x><y>30</y></point>
        <point><x>40</x><y>30</y></point>
        <point><x>35</x><y>33</y></point>
        <point><x>40</x><y>36</y></point>
        <point><x>30</x><y>36</y></point>
      </polygon>
    </shape>
  </environmentObstacle>
  <planningProblem id="40">
    <initialState>
      <position><point><x>0.5</x><y>0</y></point></position>
      <velocity><exact>5</exact></velocity>
      <orientation><exact>0</exact></orientation>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
      <time><exact>0</exact></time>
    </initialState>
    <goalState>
      <time><intervalStart>5</intervalStart><intervalEnd>10</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
)";

/// 1-based line of the first occurrence of `needle` in `text` (0 if absent).
inline std::size_t lineOf(std::string_view text, std::string_view needle) {
  const std::size_t p = text.find(needle);
  if (p == std::string_view::npos) return 0;
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
}

/// `text` with the first occurrence of `from` replaced by `to` (unchanged if absent).
inline std::string replaced(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const std::size_t p = s.find(from);
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

}  // namespace safeset::traffic::testing
