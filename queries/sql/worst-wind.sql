-- Each design's worst case over reference winds of 2-5 m/s (a database with a wind axis:
-- aerostat build --wind-m-per-s 2:5 -o data/wind.parquet): the lowest altitude, the longest
-- drift, the highest stress, and at how many of the speeds it is grounded. The smallest designs
-- that stay aloft and above 3 km at every one of them.
SELECT diameter_m, tether_length_m,
       min(altitude_m) AS worst_altitude_m,
       max(drift_m) AS worst_drift_m,
       max(stress_max_pa) AS worst_stress_pa,
       sum(CASE WHEN status = 'grounded' THEN 1 ELSE 0 END) AS grounded_winds
FROM design
WHERE wind_speed_m_per_s BETWEEN 2 AND 5
GROUP BY diameter_m, tether_length_m
HAVING min(altitude_m) > 3000 AND sum(CASE WHEN status = 'grounded' THEN 1 ELSE 0 END) = 0
ORDER BY diameter_m, tether_length_m
LIMIT 5
