rate_hz: 30
node:
  domain_id: 999
