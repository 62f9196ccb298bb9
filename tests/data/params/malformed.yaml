rate_hz: 30
duration_s: 5
node:
  domain_id: [1, 2
