<?xml version="1.0"?>
<!DOCTYPE root [<!ENTITY xxe SYSTEM "http://127.0.0.1:9/x">]>
<root BTCPP_format="4"><BehaviorTree ID="Main"><Contribute motion="&xxe;"/></BehaviorTree></root>
