# Balanced truncation (square-root method) of eq. (5)-(6) to 3rd order with the DC gain kept,
# computed by: pmfbc_design --plants config/plants/dyna1007_true.yaml --reduce 3 --match-dc --print-plants
sample_time: 0.001
axes:
  x: {num: [0, -0.004369084092717237, 0.04226336260618376, 0.09621174300253445], den: [1, -0.8893103704329695, 0.2397150640292382, -0.19532449031516524]}
  y: {num: [0, -0.0014238563294402618, 0.04402218527912242, 0.09343411551199257], den: [1, -0.8332726860981418, -0.043211762249655755, 0.03243871528908229]}
