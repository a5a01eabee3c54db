<robot name="stub"/>
