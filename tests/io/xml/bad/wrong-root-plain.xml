<?xml version="1.0"?>
<patterns version="1"/>
