!˜˜˜motor_titn_eco_s {{{{{{{{{{{{{!rate_hz{{{{nuL[¤£":""l"="es# o˜˜`
,