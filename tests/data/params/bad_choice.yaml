node:
  transport: carrier_pigeon
