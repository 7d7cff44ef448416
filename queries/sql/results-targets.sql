-- A batch's answers beside the targets they were asked for, the worst misses first
-- (--table results=data/example-results.csv --table targets=queries/example.csv).
SELECT t.id, t.drift_m AS asked_drift_m, t.altitude_m AS asked_altitude_m,
       r.status, r.diameter_m, r.tether_length_m, r.distance_m
FROM results r JOIN targets t ON r.id = t.id
ORDER BY r.distance_m DESC
LIMIT 5
