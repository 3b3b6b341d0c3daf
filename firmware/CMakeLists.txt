# firmware: see below
