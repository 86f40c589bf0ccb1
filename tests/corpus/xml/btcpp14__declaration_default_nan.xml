<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main" _mt_params='json:{"align_step_m": {"type": "float", "default": NaN}}'>
    <Sequence name="Insert">
      <Contribute motion="align"/>
    </Sequence>
  </BehaviorTree>
</root>
