-- Designs that keep the tether stress under 60 MPa above 3 km, smallest balloon first
-- (the design database, table `design`).
SELECT diameter_m, tether_length_m, altitude_m, drift_m, stress_max_pa, safety_factor
FROM design
WHERE stress_max_pa < 60000000 AND altitude_m > 3000 AND status = 'ok'
ORDER BY diameter_m, tether_length_m
LIMIT 5
